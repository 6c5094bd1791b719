// Controller `ibvs` — the traditional static visual-servoing law
//   u = −λ Â⁻¹ Δη   (m > n: −λ Â⁺ Δη, the damped least-squares pseudo-inverse;
//                    with the exact Â, d/dt ½‖Δη‖² = −λ‖P Δη‖², P = Â Â⁺)
// the comparison of the paper's Remark 4: it is only the static term of
// (17), so it has no smoothing state p and passes measurement noise
// straight to the robot. With the exact Â, Δη̇ = −λΔη: every coordinate
// decays exponentially along a straight image-space line, and the reported
// Lyapunov value H = ½‖Δη‖² never increases (λ·δt < 2).
#pragma once

#include "controllers/velocity_limit.hpp"

#include <softservo/controller.hpp>
#include <softservo/linalg.hpp>

#include <vector>

namespace softservo::controllers {

class IbvsController final : public Controller {
 public:
  explicit IbvsController(const Context& ctx);
  static std::vector<ParamSpec> params();

  void reset(int m) override;
  void update(const ControlInput& in, ControlOutput& out) override;

 private:
  double gain_;
  VelocityLimit limit_;
  RobustSolver solver_;
  Vector effort_;
};

}  // namespace softservo::controllers
