// The ROS side of softservo-sim-node: serves the world, camera and robots of
// a built pipeline over ROS topics, stepping the world in wall time.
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
// A robot whose newest command is older than command_timeout is held at
// rest (the host died or its link went). A refused command (the sim's own
// limits) is printed and the robot held; the node keeps serving.
#pragma once

#include "run/pipeline.hpp"

#include <atomic>
#include <string>
#include <vector>

namespace softservo::simnode {

struct ServerOptions {
  std::string ns = "/sim";
  double command_timeout = 0.1;                // s
  bool track = false;                          // run the file's tracker here and publish NS/points
  double period = 0.004;                       // s, the world's step in wall time
  std::vector<std::vector<std::string>> axes;  // per robot: its `axes` key, or empty
};

// Runs until `quit` is set. Returns the process exit code.
// argc/argv: for ros::init (the node's name, remappings NAME:=VALUE).
int serve(host::Pipeline& p, const ServerOptions& opt, const std::atomic<bool>& quit, int argc, char** argv);

}  // namespace softservo::simnode
