// The two passivity-based controllers. Both are the same discrete law
// (passivity_law.hpp: discretisation, inversion, velocity limit) with the
// paper's gains (passivity_params.hpp); they differ only in the static term.
//
// Controller `passivity` — the energy-motivated dynamic-state feedback law of
// the paper's eqs. (10)–(11), for an exact Â:
//
//   u = Â⁻¹ p,   ṗ = −∂U/∂η(Δη) − C p,   ∂U/∂η = sat(slope·Δη) (29)
//
// With more feature values than robot axes (m > n) Â⁻¹ is the damped
// least-squares Â⁺ and the force is projected onto range(Â)
// (passivity_law.hpp, docs/methods.md).
//
// The closed loop is the Hamiltonian system (12) with energy
// H = U + ½‖p‖² (13) and dH/dt = −pᵀCp ≤ 0 (14). With an inexact Â it
// has no robustness margin: use `robust_passivity` then.
//
// Controller `robust_passivity` — the paper's main law, eq. (17):
//
//   u = Â⁻¹ (p − c ∂U/∂η(Δη)),   ṗ = −∂U/∂η(Δη) − C p   (11)
//   ∂U/∂η = sat(slope·Δη), |·| ≤ r per coordinate      (29)
//
// With η̇ = Â u + d (16) the closed loop (18) is input-to-state stable with
// respect to the disturbance d for any c > 0 (Proposition 1): Δη stays
// bounded while d is bounded and returns to 0 when d vanishes. The small
// static term c·∂U/∂η is the "effort-controlled dissipator" of Remark 5; a
// large C keeps the motion smooth (Remark 4). Paper gains: C = 5 I,
// c = 0.01, slope 3, r = 20 px.
#pragma once

#include "controllers/passivity_law.hpp"
#include "controllers/passivity_params.hpp"

#include <softservo/controller.hpp>

#include <vector>

namespace softservo::controllers {

// Robust = true adds the ISS term c·∂U/∂η (and its parameter `iss_gain`).
template <bool Robust>
class PassivityBasedController final : public Controller {
 public:
  explicit PassivityBasedController(const Context& ctx)
      : law_(read_passivity_gains(ctx.params, ctx.task_dim, ctx.robot_coordinates(), Robust), ctx.task_dim,
             ctx.robot_coordinates()) {}
  static std::vector<ParamSpec> params() { return PassivitySettings::spec(Robust).params(); }

  void reset(int m) override { law_.reset(m); }
  void update(const ControlInput& in, ControlOutput& out) override { law_.update(in, out); }

  PassivityLaw& law() { return law_; }

 private:
  PassivityLaw law_;
};

using PassivityController = PassivityBasedController<false>;       // `passivity`
using RobustPassivityController = PassivityBasedController<true>;  // `robust_passivity`

}  // namespace softservo::controllers
