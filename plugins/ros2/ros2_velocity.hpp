// `ros2.velocity`: a velocity-controlled robot over ROS 2. Commands go out
// as geometry_msgs/msg/TwistStamped or std_msgs/msg/Float64MultiArray (the
// `commands` topic of ros2_control's forward velocity controller) with ROS
// 2's default QoS; the state comes from geometry_msgs/msg/PoseStamped or
// sensor_msgs/msg/JointState. Everything but the transport — the keys, the
// axis mapping and every safety rule (stale state, refused commands, zero on
// every stop, the watchdog) — is ros_common's VelocityCore
// (velocity_core.hpp), the same as `ros.velocity`'s.
#pragma once

#include "velocity_core.hpp"

#include <softservo/robot.hpp>

#include <memory>

namespace softservo::ros2_plugins {

class Ros2VelocityRobot final : public Robot {
 public:
  static std::vector<ParamSpec> params();
  explicit Ros2VelocityRobot(const Context& ctx);
  ~Ros2VelocityRobot() override;

  int dof() const override { return core_.dof(); }
  void start() override;
  void read(VectorRef x) override { core_.read(x); }
  Status command(VectorCRef u, double /*dt*/) override { return core_.command(u); }
  Status stop() override { return core_.stop(); }
  double max_velocity() const override { return core_.max_velocity(); }

  std::vector<std::string> log_columns() const override { return ros_common::VelocityCore::log_columns(); }
  void log_values(VectorRef out) const override { core_.log_values(out); }

 private:
  class Link;  // publication and subscription (ros2_velocity.cpp)
  std::string qos_;
  ros_common::VelocityCore core_;
  std::unique_ptr<Link> link_;
};

}  // namespace softservo::ros2_plugins
