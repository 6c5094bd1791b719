// The ROS 2 side of softservo-sim-node2: serves the world, camera and robots
// of a built pipeline as ROS 2 topics on DDS (plugins/ros2's endpoints:
// ROS 2's names, types and QoS), stepped by sim_node_core's world loop.
//
// Topics — the names of softservo-sim-node (NS = --ns, default /sim;
// i = index in [[robots]]), ROS 2's types:
//   NS/camera/image       sensor_msgs/msg/Image (mono8 or bgr8), sensor-data QoS,
//                         one per rendered frame, stamp = render time, frame_id "camera"
//   NS/robots<i>/state    sensor_msgs/msg/JointState: name = the robot's axes (or
//                         q0, q1, ...), position = x, velocity = the applied u
//   NS/robots<i>/pose     geometry_msgs/msg/PoseStamped, when every axis is x, y or z
//   NS/robots<i>/cmd_twist   geometry_msgs/msg/TwistStamped in
//   NS/robots<i>/command     std_msgs/msg/Float64MultiArray in: data[j] = u_j
//   NS/points             with --track: geometry_msgs/msg/PolygonStamped, the
//                         file's [tracker] on each published frame (NaN = invalid)
// All but the image with ROS 2's default QoS (reliable, keep last 10, volatile).
#pragma once

#include "world_loop.hpp"

namespace softservo::sim_node {

// Runs until `quit` is set. Returns the process exit code.
int serve_dds(host::Pipeline& p, const ServerOptions& opt, const std::atomic<bool>& quit);

}  // namespace softservo::sim_node
