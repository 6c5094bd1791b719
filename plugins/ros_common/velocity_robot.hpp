// What `ros.velocity` and `ros2.velocity` are alike: a Robot that is a
// VelocityCore (velocity_core.hpp) — the keys, the axis mapping and every
// safety rule (stale state, refused commands, zero on every stop, the
// watchdog) — and its log columns. A family's class adds the transport: its
// start() subscribes to the state, hands it to core(), and starts the core
// with its publisher (a VelocityCore::Link); its destructor calls
// core().shutdown() before the transport goes.
#pragma once

#include "velocity_core.hpp"

#include <softservo/robot.hpp>

#include <string>
#include <vector>

namespace softservo::ros_common {

class CoreVelocityRobot : public Robot {
 public:
  int dof() const override { return core_.dof(); }
  void read(VectorRef x) override { core_.read(x); }
  Status command(VectorCRef u, double /*dt*/) override { return core_.command(u); }
  Status stop() override { return core_.stop(); }
  double max_velocity() const override { return core_.max_velocity(); }

  std::vector<std::string> log_columns() const override { return VelocityCore::log_columns(); }
  void log_values(VectorRef out) const override { core_.log_values(out); }

 protected:
  CoreVelocityRobot(const VelocitySettings& common, double period) : core_(common, period) {}
  VelocityCore& core() { return core_; }

 private:
  VelocityCore core_;
};

}  // namespace softservo::ros_common
