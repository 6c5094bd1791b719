// The safety layer between the control law and the robots (the guard stage, docs/architecture.md §1):
// every signal is checked for finiteness, every command is limited before any
// robot sees it, and a tripped guard is a fault that stops the run.
//
// Guards (each returns Status::fault("<guard>, <values>") when it trips; the
// message is formatted only then, so the ok path never allocates):
//   non-finite x / s / eta / A / u     — NaN or Inf in a signal
//   ill-conditioned Jacobian estimate  — cond(Â) > [safety] max_condition
//   task-space box                     — x, or x + u·δt, outside [box_min, box_max]
// Limits (the command is changed, `limited` is set, the run goes on):
//   velocity      — u scaled down uniformly (direction kept) until every |u_i| <= vmax_i
//   acceleration  — the change from the last command sent is scaled down until
//                   every |Δu_i| <= amax_i·δt (a ramp, direction of Δu kept)
// Both hold exactly, as doubles, for the command that leaves: the scaled
// values are clamped, since a product can round one ulp above a limit that a
// robot server checks exactly (and refuses).
#pragma once

#include "config/pipeline_config.hpp"
#include "softservo/robot.hpp"
#include "softservo/types.hpp"

#include <memory>

namespace softservo::host {

struct RobotSlot;

class SafetyLayer {
 public:
  SafetyLayer();
  ~SafetyLayer();

  // Per-coordinate velocity limit: the smaller of [safety] max_velocity and
  // each robot's own max_velocity(). The box: [safety] box_min/box_max
  // intersected with each robot's declared workspace (declared_workspace()).
  // m feature values, n robot coordinates
  // (the limits and the box have n entries; Â is m × n). Allocates
  // everything the loop needs.
  void configure(const SafetySettings& s, int m, int n, const std::vector<RobotSlot>& robots, double dt = 0.004);
  // A square task, m = n.
  void configure(const SafetySettings& s, int m, const std::vector<RobotSlot>& robots, double dt = 0.004) {
    configure(s, m, m, robots, dt);
  }

  // [loop] Fault "non-finite <name>, <name> = [..]" when v has a NaN or Inf.
  Status check_finite(const char* name, VectorCRef v) const;
  // [loop] Fault when a point flagged valid has a non-finite coordinate.
  Status check_points(const PointSet& s) const;
  // [loop] Fault when x is outside the task-space box.
  Status check_position(VectorCRef x) const;

  // [loop] Fault when u is not finite, or when x + u·δt would leave the box.
  // Otherwise applies the velocity and acceleration limits in place.
  Status limit_command(VectorRef u, VectorCRef x, bool& limited);
  // [loop] Same without the box (no position known); kept for callers of the
  // first version.
  Status limit_command(VectorRef u, bool& limited);

  // [loop] Records what was actually sent this cycle (zero on a hold), the
  // reference of the next acceleration limit.
  void sent(VectorCRef u) { last_u_ = u; }

  // [loop] Fault when Â is not finite or its condition number exceeds the limit.
  Status check_jacobian(MatrixCRef A);
  double last_condition() const { return last_condition_; }

  const Vector& velocity_limit() const { return vmax_; }
  const Vector& acceleration_limit() const { return amax_; }

 private:
  struct Svd;
  std::unique_ptr<Svd> svd_;
  Vector vmax_, amax_, box_min_, box_max_, last_u_;
  double dt_ = 0.004;
  double max_condition_ = 1e8;
  double last_condition_ = 1.0;
};

// The box a robot declares it stays inside (softservo/workspace.hpp), dof()
// entries each, ±infinity where it declares no bound; false when the robot
// does not implement Workspace (lo and hi are then left as they were).
bool declared_workspace(const Robot& robot, VectorRef lo, VectorRef hi);

// "[1.5, nan]" for fault messages (allocates: only on the fault path).
std::string format_vector(VectorCRef v);

}  // namespace softservo::host
