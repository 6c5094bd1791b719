// Controller `hirai_wada` — the model-based iterative baseline of the
// paper's Fig. 10, after Hirai & Wada [9] ("indirect simultaneous
// positioning ... based on an uncertain model"): the robot moves grasped
// points of a deformable object so that other, positioned points reach
// their targets, using a Jacobian from an approximate model and NO online
// estimation. Formulation (docs/methods.md has the derivation and why it is
// faithful):
//
//   object model:  a planar lattice of cells[0] × cells[1] square cells
//                  (default 2 × 2, i.e. 3 × 3 nodes), springs of stiffness
//                  `spring_constant` (0.5, as in the paper's comparison) on
//                  every edge and diagonal; `fixed_nodes` clamped,
//                  `grasped_nodes` moved by the robot, `positioned_nodes`
//                  observed. Linearised at rest: δp = J_obj δx
//                  (lattice_model.hpp).
//   camera model:  fixed, calibrated: δs = S δp with
//                  S = camera_scale · R(camera_roll_deg) · diag(1, ±1).
//   Jacobian:      J = (I ⊗ S) J_obj, m × n (2 per positioned node by 2 per
//                  grasped node), computed once.
//   law:           u = −λ J⁻¹ Δη, the velocity form of the iterative update
//                  x_{k+1} = x_k − λ δt J⁻¹ (η_k − η*); with more positioned
//                  than grasped nodes (m > n), J⁺, the damped least squares.
//
// The estimator's Â is ignored by design. When the real camera differs from
// the model (e.g. rolled by 30°: the paper's HW2), the closed loop becomes
// Δη̇ = −λ R(30°) Δη: still convergent (the model error keeps the symmetric
// part positive definite, the robustness [9] proves) but along a curved,
// longer image-space path. Point features only: η must be the (u, v) of the
// positioned nodes, in order, and x the (x, y) of the grasped nodes.
#pragma once

#include "controllers/velocity_limit.hpp"

#include <softservo/controller.hpp>
#include <softservo/linalg.hpp>

#include <vector>

namespace softservo::controllers {

class HiraiWadaController final : public Controller {
 public:
  explicit HiraiWadaController(const Context& ctx);
  static std::vector<ParamSpec> params();

  void reset(int m) override;
  void update(const ControlInput& in, ControlOutput& out) override;
  // The condition of its own model Jacobian (the host's `cond` is that of the
  // estimator's Â, which this law ignores).
  std::vector<std::string> log_columns() const override { return {"model_condition"}; }
  void log_values(VectorRef out) const override { out(0) = solver_.last_condition(); }

  // The model Jacobian J = (I ⊗ S) J_obj.
  const Matrix& model_jacobian() const { return jacobian_; }

 private:
  double gain_;
  Matrix jacobian_;
  VelocityLimit limit_;
  RobustSolver solver_;
  Vector effort_;
};

}  // namespace softservo::controllers
