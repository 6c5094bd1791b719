// Starting a softservo-robot-server for one run (tcp_velocity's spawn =
// true): the program found beside the host program (or on PATH), started in
// its own process group on 127.0.0.1 with an ephemeral port, and the port it
// reports read back from its first line of output.
#pragma once

#include <softservo/params.hpp>
#include <softservo/process.hpp>

#include <string>

namespace softservo::robots {

// How long a spawned server may take to end after SIGTERM before SIGKILL.
inline constexpr double kRobotServerGraceS = 1.0;

struct RobotServerLaunch {
  std::string program;   // empty: softservo-robot-server beside the host program, then PATH
  std::string base_dir;  // a relative `program` is looked up here first (the pipeline's directory)
  int dof = 0;
  double period = 0.0;           // the control period, for --period and the server's client timeout
  double connect_timeout = 0.0;  // the longest wait for the server's port line, and its handshake timeout
  Doubles limits;                // --max-velocity, --max-acceleration, --limit (0 = none), in that order
};

struct LaunchedRobotServer {
  ChildProcess process;
  int port;
};

// Throws Error (prefixed "tcp_velocity: ") when the program cannot be
// started or reports no port within connect_timeout, and Interrupted when
// the host asks to stop while it waits.
LaunchedRobotServer launch_robot_server(const RobotServerLaunch& launch);

}  // namespace softservo::robots
