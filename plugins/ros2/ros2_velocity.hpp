// `ros2.velocity`: a velocity-controlled robot over ROS 2. Commands go out
// as geometry_msgs/msg/TwistStamped or std_msgs/msg/Float64MultiArray (the
// `commands` topic of ros2_control's forward velocity controller) with ROS
// 2's default QoS; the state comes from geometry_msgs/msg/PoseStamped or
// sensor_msgs/msg/JointState. Everything but the transport — the keys, the
// axis mapping and every safety rule (stale state, refused commands, zero on
// every stop, the watchdog) — is ros_common's VelocityCore
// (velocity_core.hpp), the same as `ros.velocity`'s, through ros_common's
// CoreVelocityRobot.
#pragma once

#include "velocity_robot.hpp"

#include <memory>

namespace softservo::ros2 {

class Ros2VelocityRobot final : public ros_common::CoreVelocityRobot {
 public:
  static std::vector<ParamSpec> params();
  explicit Ros2VelocityRobot(const Context& ctx);
  ~Ros2VelocityRobot() override;

  void start() override;

 private:
  class Link;  // publication and subscription (ros2_velocity.cpp)
  std::string qos_;
  std::unique_ptr<Link> link_;
};

}  // namespace softservo::ros2
