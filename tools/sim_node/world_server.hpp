// The ROS 1 side of softservo-sim-node: serves the world, camera and robots
// of a built pipeline over ROS topics (sim_node_core's world_loop.hpp steps
// them).
//
// Topics (NS = --ns, default /sim; i = index in [[robots]]):
//   NS/camera/image       sensor_msgs/Image (image_transport), one per rendered
//                         frame at the camera's fps, stamp = render time
//   NS/robots<i>/state    sensor_msgs/JointState: name = the robot's axes (or
//                         q0, q1, ...), position = x, velocity = the applied u
//   NS/robots<i>/pose     geometry_msgs/PoseStamped, when every axis is x, y or z
//                         (position = x on those axes, the rest 0)
//   NS/robots<i>/cmd_twist   geometry_msgs/TwistStamped in: linear x y z on the
//                            axes of those names (else coordinate i = entry i of
//                            linear xyz, angular xyz)
//   NS/robots<i>/command     std_msgs/Float64MultiArray in: data[j] = u_j
//   NS/points             with --track: geometry_msgs/PolygonStamped, the file's
//                         [tracker] run on each published frame (u, v in px, NaN =
//                         invalid; stamp = the frame's): a stand-in for a lab's own
//                         perception node feeding ros.points
#pragma once

#include "world_loop.hpp"

namespace softservo::sim_node {

// Runs until `quit` is set. Returns the process exit code.
// argc/argv: for ::ros::init (the node's name, remappings NAME:=VALUE).
int serve_ros1(host::Pipeline& p, const ServerOptions& opt, const std::atomic<bool>& quit, int argc, char** argv);

}  // namespace softservo::sim_node
