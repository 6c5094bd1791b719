#include "robot_server_launcher.hpp"

#include "interruptible_wait.hpp"

#include <softservo/error.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <vector>

namespace softservo::robots {

namespace fs = std::filesystem;

namespace {

// Every value passed to the spawned server keeps all its digits
// (std::to_string's six decimals turned a limit of 1e-7 into 0).
std::string exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string server_program(const RobotServerLaunch& launch) {
  std::string path = launch.program;
  if (!path.empty() && fs::path(path).is_relative() && fs::exists(fs::path(launch.base_dir) / path))
    return (fs::path(launch.base_dir) / path).string();
  if (!path.empty()) return path;
  std::error_code ec;
  const fs::path exe_dir = fs::read_symlink("/proc/self/exe", ec).parent_path();
  for (const fs::path& candidate : {exe_dir / "softservo-robot-server", exe_dir / ".." / "softservo-robot-server"})
    if (!ec && fs::exists(candidate)) return candidate.string();
  return "softservo-robot-server";  // PATH
}

std::vector<std::string> server_argv(const std::string& program, const RobotServerLaunch& launch) {
  std::vector<std::string> args{program,
                                "--host",
                                "127.0.0.1",
                                "--port",
                                "0",
                                "--dof",
                                std::to_string(launch.dof),
                                "--period",
                                exact(launch.period),
                                "--once",
                                "--timeout",
                                exact(std::max(1.0, 50 * launch.period)),
                                "--handshake-timeout",
                                exact(launch.connect_timeout)};
  const char* names[] = {"--max-velocity", "--max-acceleration", "--limit"};
  for (std::size_t i = 0; i < launch.limits.size() && i < 3; ++i)
    if (launch.limits[i] > 0) {
      args.emplace_back(names[i]);
      args.push_back(exact(launch.limits[i]));
    }
  return args;
}

// The server prints "...: listening on 127.0.0.1:PORT" when it accepts.
int read_port(ChildProcess& server, const std::string& path, double timeout) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  bool ended = false;
  while (server.out().find('\n') == std::string::npos && std::chrono::steady_clock::now() < deadline && !ended) {
    detail::throw_if_stop_requested("starting the robot server");
    ended = server.poll(0.05);
  }
  const std::string line = server.out();
  // Its one line read, the pipe is closed: nobody would drain it during the
  // run (the server writes nothing else to stdout; its messages go to
  // stderr, the host's).
  server.close_pipes();
  const auto colon = line.rfind(':');
  if (line.find("listening on") == std::string::npos || colon == std::string::npos) {
    const std::string why = server.finished() ? " (it ended: " + server.exit().describe() + ")" : "";
    throw Error("tcp_velocity: " + path + " did not report its port within connect_timeout" + why);
  }
  return std::atoi(line.c_str() + colon + 1);
}

}  // namespace

LaunchedRobotServer launch_robot_server(const RobotServerLaunch& launch) {
  const std::string path = server_program(launch);
  // Its own process group: a Ctrl-C at the terminal reaches the host, which
  // stops the arm through the driver before it ends the server.
  ChildOptions o;
  o.out = ChildStream::capture;
  o.capture_limit = 4096;
  std::optional<ChildProcess> server;
  try {
    server = ChildProcess::spawn(server_argv(path, launch), o);
  } catch (const Error& e) {
    throw Error(std::string("tcp_velocity: ") + e.what());
  }
  try {
    const int port = read_port(*server, path, launch.connect_timeout);
    return {std::move(*server), port};
  } catch (...) {
    server->terminate(kRobotServerGraceS);
    throw;
  }
}

}  // namespace softservo::robots
