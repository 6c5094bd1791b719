// softservo-robot-server as a child process of a test, on 127.0.0.1 and the
// free port it reports, and a raw protocol client for it. The process is
// always stopped (SIGTERM, then SIGKILL) when the handle goes.
#pragma once

#include "robot_protocol.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace softservo::testing {

inline void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

// A server process started by the test, with the port it reported.
struct ServerProcess {
  pid_t pid = -1;
  int port = 0;
  ServerProcess() = default;
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;
  ServerProcess(ServerProcess&& o) noexcept : pid(o.pid), port(o.port) { o.pid = -1; }
  ~ServerProcess() { terminate(); }
  bool running() const {
    int status = 0;
    return pid > 0 && ::waitpid(pid, &status, WNOHANG) == 0;
  }
  // Waits up to 2 s for the process to exit by itself, then kills it.
  void wait() {
    if (pid <= 0) return;
    int status = 0;
    for (int i = 0; i < 400 && ::waitpid(pid, &status, WNOHANG) == 0; ++i) sleep_s(0.005);
    if (::waitpid(pid, &status, WNOHANG) == 0) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
    }
    pid = -1;
  }
  void terminate() {
    if (pid <= 0) return;
    ::kill(pid, SIGTERM);
    wait();
  }
};

// Starts `command` (through /bin/sh, exec'd) and reads the port from its
// first line of output ("...: listening on 127.0.0.1:PORT").
inline ServerProcess run_command_async(const std::string& command) {
  ServerProcess sp;
  int out[2];
  if (::pipe(out) != 0) return sp;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, out[1], 1);
  posix_spawn_file_actions_addclose(&fa, out[0]);
  const std::string exec_command = "exec " + command;
  const char* argv[] = {"/bin/sh", "-c", exec_command.c_str(), nullptr};
  if (posix_spawn(&sp.pid, "/bin/sh", &fa, nullptr, const_cast<char**>(argv), environ) != 0) sp.pid = -1;
  posix_spawn_file_actions_destroy(&fa);
  ::close(out[1]);
  std::string line;
  char c;
  pollfd p{out[0], POLLIN, 0};
  while (line.find('\n') == std::string::npos && ::poll(&p, 1, 5000) > 0 && ::read(out[0], &c, 1) == 1) line += c;
  ::close(out[0]);
  const auto colon = line.rfind(':');
  if (colon != std::string::npos) sp.port = std::atoi(line.c_str() + colon + 1);
  return sp;
}

// A raw client of the protocol (no driver): whatever bytes a test wants.
struct RawClient {
  int fd = -1;
  robot_protocol::Decoder decoder;
  explicit RawClient(int port, int receive_buffer = 0) {
    fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (receive_buffer > 0) setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof receive_buffer);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
    if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      ::close(fd);
      fd = -1;
    }
  }
  ~RawClient() {
    if (fd >= 0) ::close(fd);
  }
  RawClient(const RawClient&) = delete;
  RawClient& operator=(const RawClient&) = delete;
  bool connected() const { return fd >= 0; }

  bool send(robot_protocol::MsgType type, const std::vector<double>& v, std::uint32_t seq = 1, int count = -1) {
    robot_protocol::Message m;
    m.h.type = static_cast<std::uint16_t>(type);
    m.h.count = static_cast<std::uint16_t>(count >= 0 ? count : static_cast<int>(v.size()));
    m.h.seq = seq;
    for (std::size_t i = 0; i < v.size() && i < m.v.size(); ++i) m.v[i] = v[i];
    unsigned char buf[robot_protocol::kMaxMessageBytes];
    const std::size_t n = robot_protocol::encode(m, buf);
    return send_bytes(buf, n);
  }
  bool hello(double period, double watchdog, double dof, std::uint32_t seq = 1) {
    return send(robot_protocol::MsgType::Hello, {period, watchdog, dof}, seq);
  }
  bool send_bytes(const void* data, std::size_t n) {
    return fd >= 0 && ::send(fd, data, n, MSG_NOSIGNAL) == static_cast<ssize_t>(n);
  }

  // What the server sent within `timeout_s`, until it closed (closed = true)
  // or `stop_at` arrived. Returns the messages.
  std::vector<robot_protocol::Message> read_for(double timeout_s, bool& closed,
                                                robot_protocol::MsgType stop_at = robot_protocol::MsgType::Error) {
    std::vector<robot_protocol::Message> got;
    closed = false;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < deadline) {
      robot_protocol::Message m;
      auto r = decoder.next(m);
      if (r == robot_protocol::Decoder::Result::Message) {
        got.push_back(m);
        if (m.type() == stop_at) return got;
        continue;
      }
      if (r != robot_protocol::Decoder::Result::NeedMore) return got;
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, 5) <= 0) continue;
      const ssize_t k = robot_protocol::receive_available(fd, decoder);
      if (k == 0 || k == -1) {
        closed = true;
        return got;
      }
    }
    return got;
  }
  // The ERROR code the server answered within `timeout_s` (-1: none).
  int error_code(double timeout_s = 2.0) {
    bool closed = false;
    const auto got = read_for(timeout_s, closed);
    for (const auto& m : got)
      if (m.type() == robot_protocol::MsgType::Error && m.h.count >= 1) return static_cast<int>(m.v[0]);
    return -1;
  }
};

}  // namespace softservo::testing
