// What the ROS 1 and ROS 2 malformed-input tests share (no ROS header): the
// host's pipeline and what a run that met a malformed message must leave.
//
// The host runs `softservo run PIPELINE --clock wall` with the family's
// camera (or its points tracker, without a camera) and velocity robot on
// the test's topics; the test publishes good messages until the robot
// moves, then the malformed one. The run must stop on a fault naming the
// rule, every robot at rest: the last command on the command topic is zero.
#pragma once

#include <string>

namespace softservo::rostest {

// The topics the pipeline reads and writes (under /m).
inline constexpr const char* kMalformedCamera = "/m/camera";
inline constexpr const char* kMalformedPoints = "/m/points";
inline constexpr const char* kMalformedPose = "/m/pose";
inline constexpr const char* kMalformedCommands = "/m/cmd_vel";

// `family`: "ros" or "ros2". With `camera`, the family's camera on
// kMalformedCamera (64x48 frames) and the `linear` test tracker (points from
// x); without, the family's points tracker on kMalformedPoints (3 points).
// The robot: twist commands out, pose state in, axes x and y. Its stale
// timeout and the camera's and points' timeouts are long (2 to 5 s), so that
// only the malformed message can stop the run; the task cannot converge in
// its 30 s (the point never moves).
inline std::string malformed_input_pipeline(const std::string& family, bool camera) {
  std::string p = R"([task]
name      = "malformed-input"
period    = 0.004
duration  = 30.0
tolerance = [0.5, 0.5]
)";
  if (camera)
    p += "\n[camera]\nplugin = \"" + family + ".camera\"\ntopic = \"" + kMalformedCamera + "\"\ntimeout = 5.0\n" +
         R"(
[tracker]
plugin = "linear"
initial_points = [[300.0, 200.0]]
B = [[2.0, 0.3], [-0.4, 1.5]]
)";
  else
    p += "\n[tracker]\nplugin = \"" + family + ".points\"\ntopic = \"" + kMalformedPoints +
         "\"\ncount = 3\ntimeout = 2.0\n";
  p += R"(
[[features]]
plugin = "point"
points = [0]
target = [340.0, 250.0]

[estimator]
plugin = "fixed"
matrix = [[2.0, 0.3], [-0.4, 1.5]]

[controller]
plugin = "passivity"

[[robots]]
plugin        = ")" +
       family + R"(.velocity"
command_topic = ")" +
       kMalformedCommands + R"("
state_topic   = ")" +
       kMalformedPose + R"("
axes          = ["x", "y"]
stale_timeout = 2.0

[safety]
max_velocity = 0.05
)";
  return p;
}

}  // namespace softservo::rostest
