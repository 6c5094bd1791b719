// `ros.velocity`: a velocity-controlled robot over ROS 1. Everything but the
// transport — the keys, the axis mapping and every safety rule (stale state,
// refused commands, zero on every stop, the watchdog) — is ros_common's
// VelocityCore (velocity_core.hpp), the same as `ros2.velocity`'s, through
// ros_common's CoreVelocityRobot; this class subscribes to the state and
// publishes what the core hands it.
#pragma once

#include "velocity_robot.hpp"

#include <memory>

namespace softservo::ros {

class RosVelocityRobot final : public ros_common::CoreVelocityRobot {
 public:
  static std::vector<ParamSpec> params();
  explicit RosVelocityRobot(const Context& ctx);
  ~RosVelocityRobot() override;

  void start() override;

 private:
  class Link;  // publisher and subscription (ros_velocity.cpp)
  double master_timeout_;
  std::unique_ptr<Link> link_;
};

}  // namespace softservo::ros
