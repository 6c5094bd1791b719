// The simulated world of a pipeline file, stepped in wall time and served
// through a middleware: what softservo-sim-node (ROS 1) and
// softservo-sim-node2 (ROS 2) share. No ROS or DDS header: each node
// implements WorldPorts with its own messages.
//
// The loop steps the world at the file's task.period, each step as long as
// the time that really passed (capped at 5 periods, so a slow solve slows
// the world down instead of making it jump); applies each robot's newest
// command, or zero when it is older than command_timeout (the host died or
// its link went); holds a robot whose command the simulation refused (its
// own limits) until the next command; publishes every new camera frame
// (and, with track, the file's tracker run on it) and every robot's state.
#pragma once

#include "run/pipeline.hpp"

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace softservo::sim_node {

struct ServerOptions {
  std::string ns = "/sim";
  double command_timeout = 0.1;                // s
  bool track = false;                          // run the file's tracker here and publish NS/points
  double period = 0.004;                       // s, the world's step in wall time
  std::vector<std::vector<std::string>> axes;  // per robot: its `axes` key, or empty
};

// One robot's side of the node: the newest command in, the state out.
struct RobotPort {
  host::RobotSlot* slot = nullptr;
  int index = 0;                   // in [[robots]]
  std::vector<std::string> names;  // JointState names: the robot's axes, or q0, q1, ...
  std::vector<int> linear;         // per coordinate: 0..5 into (linear xyz, angular xyz) of a twist
  bool cartesian = false;          // every axis is x, y or z: a PoseStamped state too
  std::mutex mutex;
  Vector u;
  std::chrono::steady_clock::time_point stamp{};
  Vector applied, x;
  bool held = false;  // the last command was refused: at rest until a new one

  // A command from the middleware's thread: entries past n are zero.
  void take(const double* v, int n);
  // A twist (linear xyz, angular xyz) mapped onto the axes.
  void take_twist(const double twist[6]);
};

// What a node publishes; called from the loop's thread.
class WorldPorts {
 public:
  virtual ~WorldPorts();
  // A new rendered frame, stamped `stamp` (wall clock, s since the epoch).
  virtual void publish_frame(const Frame& frame, double stamp) = 0;
  // The tracked points of that frame (NaN = invalid), same stamp.
  virtual void publish_points(const PointSet& s, double stamp) = 0;
  // A robot's state after this step: x and the applied u.
  virtual void publish_state(RobotPort& robot, double stamp) = 0;
  // False when the middleware shut down (the loop ends).
  virtual bool ok() { return true; }
};

// The robots' ports (started, axes mapped), before the middleware connects
// them. Throws on a robot that cannot start.
std::vector<std::unique_ptr<RobotPort>> make_ports(host::Pipeline& p, const ServerOptions& opt);

// Starts the camera and the world, then runs until `quit` (or !ports.ok()).
// Returns the exit code: 0, 1 on a world failure, 2 on a set-up error.
int run_world(host::Pipeline& p, const ServerOptions& opt, std::vector<std::unique_ptr<RobotPort>>& robots,
              WorldPorts& ports, const std::atomic<bool>& quit, const char* program);

}  // namespace softservo::sim_node
