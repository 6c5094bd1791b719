// `mock`: a robot whose coordinates integrate the commanded velocity exactly,
// x ← x + u·δt. For testing the piping of a pipeline (no kinematics, no
// dynamics), like ros2_control's mock hardware.
#pragma once

#include "softservo/params.hpp"
#include "softservo/robot.hpp"
#include "softservo/workspace.hpp"

namespace softservo::testworld {

class MockRobot final : public Robot, public Workspace {
 public:
  explicit MockRobot(const Context& ctx);
  static std::vector<ParamSpec> params();

  int dof() const override { return static_cast<int>(x_.size()); }
  void start() override {}
  void read(VectorRef x) override { x = x_; }
  Status command(VectorCRef u, double dt) override;
  Status stop() override;
  double max_velocity() const override { return max_velocity_; }
  // [workspace_min, workspace_max] (±infinity by default: no bound).
  void workspace(VectorRef lo, VectorRef hi) const noexcept override {
    lo = lo_;
    hi = hi_;
  }

  std::vector<std::string> log_columns() const override;
  // No extra columns (log_columns() is empty), so nothing to write: writing
  // out(0) here overran the host's zero-length buffer.
  void log_values(VectorRef) const override {}

 private:
  Vector x_;
  static Vector per_dof(const Doubles& v, int n, const char* key);

  Vector v_;        // last accepted velocity (zero after stop)
  Vector lo_, hi_;  // the workspace
  double max_velocity_;
  long commands_ = 0;
};

}  // namespace softservo::testworld
