// `ros.velocity`: a velocity-controlled robot over ROS 1. Everything but the
// transport — the keys, the axis mapping and every safety rule (stale state,
// refused commands, zero on every stop, the watchdog) — is ros_common's
// VelocityCore (velocity_core.hpp), the same as `ros2.velocity`'s; this
// class subscribes to the state and publishes what the core hands it.
#pragma once

#include "velocity_core.hpp"

#include <softservo/robot.hpp>

#include <memory>

namespace softservo::ros_plugins {

class RosVelocityRobot final : public Robot {
 public:
  static std::vector<ParamSpec> params();
  explicit RosVelocityRobot(const Context& ctx);
  ~RosVelocityRobot() override;

  int dof() const override { return core_.dof(); }
  void start() override;
  void read(VectorRef x) override { core_.read(x); }
  Status command(VectorCRef u, double /*dt*/) override { return core_.command(u); }
  Status stop() override { return core_.stop(); }
  double max_velocity() const override { return core_.max_velocity(); }

  std::vector<std::string> log_columns() const override { return ros_common::VelocityCore::log_columns(); }
  void log_values(VectorRef out) const override { core_.log_values(out); }

 private:
  class Link;  // publisher and subscription (ros_velocity.cpp)
  double master_timeout_;
  ros_common::VelocityCore core_;
  std::unique_ptr<Link> link_;
};

}  // namespace softservo::ros_plugins
