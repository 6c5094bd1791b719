// softservo-robot-server as a child process of a test, on 127.0.0.1 and the
// free port it reports, and a raw protocol client for it. The process is
// always stopped when the handle goes.
#pragma once

#include <softservo/robot_protocol.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <softservo/process.hpp>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace softservo::testing {

inline void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

// A server process started by the test (softservo/process.hpp: its own
// process group, killed if the test dies), with the port it reported.
struct ServerProcess {
  std::optional<ChildProcess> child;
  int port = 0;
  pid_t pid() const { return child ? child->pid() : -1; }
  bool running() { return child && !child->poll(); }
  // Waits up to 2 s for the process to exit by itself, then kills it.
  void wait() {
    if (child && !child->poll(2.0)) child->kill();
  }
  // SIGTERM, then SIGKILL when it has not ended within 2 s.
  void terminate() {
    if (child) child->terminate(2.0);
  }
};

// Starts `command` (through /bin/sh, exec'd) and reads the port from its
// first line of output ("...: listening on 127.0.0.1:PORT"), waiting up to 5 s.
inline ServerProcess run_command_async(const std::string& command) {
  ServerProcess sp;
  ChildOptions opt;
  opt.out = ChildStream::capture;
  try {
    sp.child = ChildProcess::spawn({"/bin/sh", "-c", "exec " + command}, opt);
  } catch (const std::exception&) {
    return sp;
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (sp.child->out().find('\n') == std::string::npos && std::chrono::steady_clock::now() < deadline &&
         !sp.child->poll(0.05)) {
  }
  const std::string line = sp.child->out();
  sp.child->close_pipes();  // the one line was all: later output goes nowhere (the server ignores SIGPIPE)
  const auto colon = line.rfind(':');
  if (colon != std::string::npos && line.find('\n') != std::string::npos) sp.port = std::atoi(line.c_str() + colon + 1);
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
