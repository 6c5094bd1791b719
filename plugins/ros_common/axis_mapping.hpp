// How the task coordinates of `ros.velocity` and `ros2.velocity` map onto
// ROS messages (the same in ROS 1 and ROS 2) — plain
// data, no ROS, so it is unit-tested without a master.
//
// Each coordinate i names one entry of the robot's interface, with an
// optional leading '-' that flips its sign both ways (x_i = −raw,
// raw command = −u_i), for a robot whose axis points the other way:
//   * Cartesian (TwistStamped commands, PoseStamped state): x y z (linear,
//     m) and rx ry rz (angular: rad/s commanded; the pose's roll, pitch, yaw
//     read back, rad);
//   * joints (JointState state): the joint's name in JointState.name;
//   * Float64MultiArray commands: the index into data given by
//     command_indices (default: coordinate i → data[i]).
#pragma once

#include <string>
#include <vector>

namespace softservo::ros_common {

struct AxisRef {
  std::string name;    // without the sign
  double sign = 1.0;   // +1 or −1
  int cartesian = -1;  // 0..5 for x y z rx ry rz, −1 when not a Cartesian name
};

// Parses "x", "-rz", "elbow_joint", "-wrist_1". Empty names are refused
// (std::invalid_argument with the reason).
AxisRef parse_axis(const std::string& text);

// Every entry parsed; with `cartesian`, every name must be one of
// x y z rx ry rz (std::invalid_argument naming the first that is not).
std::vector<AxisRef> parse_axes(const std::vector<std::string>& texts, bool cartesian);

// roll, pitch, yaw (rad; Z-Y-X, the ROS convention) of a unit quaternion.
void quaternion_to_rpy(double qx, double qy, double qz, double qw, double rpy[3]);

}  // namespace softservo::ros_common
