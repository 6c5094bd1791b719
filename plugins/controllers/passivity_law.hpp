// The energy-shaping velocity law shared by `passivity` (eqs. 10–11) and
// `robust_passivity` (eq. 17):
//
//   ṗ = −∂U/∂η(Δη) − C p                     (11)
//   u = Â⁻¹ (p − c ∂U/∂η(Δη))                (17; c = 0 gives 10)
//
// with ∂U/∂η = sat(slope·Δη) (29), C = diag(damping) > 0, and the energy
// H = U(Δη) + ½ pᵀp (13), for which dH/dt = −c‖∂U/∂η‖² − pᵀCp + ∂U/∂η·d
// along (18).
//
// Discretisation (period δt): p is stepped semi-implicitly,
//   p⁺ = (p − δt ∂U/∂η(Δη)) ./ (1 + δt C),
// explicit in the potential force and implicit in the damping, so the
// damping never overshoots whatever C·δt is; u uses p⁺. The reported state
// and energy are those of the measurement instant, p(t) and
// H(Δη(t), p(t)). With the exact Â (Δη⁺ = Δη + δt·p⁺ for c = 0) convexity
// of U (gradient Lipschitz with constant `slope`) gives
//   H⁺ − H ≤ −δt·(min C − slope·δt/2)·‖p⁺‖² − ½‖p⁺ − p‖²,
// so H never increases whenever slope·δt < 2·min C (paper: 0.012 < 10).
//
// More feature values than robot axes (Â m × n, m > n; docs/methods.md):
// Â⁻¹ becomes the damped least-squares Â⁺ and the potential's force is
// projected onto what the robots can move, P = Â Â⁺:
//
//   ṗ = −P ∂U/∂η(Δη) − C p,   u = Â⁺ (p − c ∂U/∂η(Δη)),
//
// for which dH/dt = −c‖P ∂U/∂η‖² − pᵀCp + ∂U/∂η·d still (P is symmetric,
// whatever the damping), H is the same function of p ∈ R^m and Δη. P ∂U/∂η
// is computed as Â (Â⁺ ∂U/∂η), never as a matrix. At m = n, P = I exactly
// and is not computed: the square law is the one above, bit for bit.
//
// Â⁻¹ is never a raw inverse: RobustSolver (LU where Â is provably well
// conditioned, else SVD damped below σ_max/max_condition). The velocity limit scales u uniformly by κ and scales
// p by the same κ (anti-windup: p never stores a velocity the robot was not
// allowed to execute; this only removes energy).
#pragma once

#include "controllers/saturated_potential.hpp"
#include "controllers/velocity_limit.hpp"

#include <softservo/controller.hpp>
#include <softservo/linalg.hpp>

namespace softservo::controllers {

struct PassivityGains {
  Vector damping;       // C diagonal, m entries, > 0
  double iss_gain = 0;  // c ≥ 0 (0 = the plain law 10)
  double slope = 3.0;
  Vector limit;         // r, m entries
  Vector max_velocity;  // n entries, 0 = none
  double max_condition = 1e4;
};

class PassivityLaw {
 public:
  PassivityLaw() = default;
  // m feature values, n ≤ m robot coordinates.
  PassivityLaw(const PassivityGains& gains, int m, int n);
  PassivityLaw(const PassivityGains& gains, int m) : PassivityLaw(gains, m, m) {}

  void reset(int m);
  // [loop]
  void update(const ControlInput& in, ControlOutput& out);

  const PassivityGains& gains() const { return gains_; }
  double last_condition() const { return solver_.last_condition(); }
  // The solver of Â⁻¹, e.g. to force its SVD path (bench_methods_cycle).
  RobustSolver& solver() { return solver_; }

 private:
  void resize(int m);
  // [loop] p⁺ with the projected force, and u = Â⁺(p⁺ − c∇U), for m > n.
  void update_least_squares(const ControlInput& in, ControlOutput& out);

  PassivityGains gains_;
  int n_ = 0;
  SaturatedPotential potential_;
  VelocityLimit limit_;
  RobustSolver solver_;
  Vector p_, grad_, effort_;
  Vector reach_, projected_;  // m > n only: Â⁺∇U (n) and P∇U = Â Â⁺∇U (m)
};

// Reads the shared parameters (damping, slope, limit, max_velocity,
// max_condition and, when `with_iss_gain`, iss_gain) for task dimension m
// and robot dimension n.
PassivityGains read_passivity_gains(const Params& p, int m, int n, bool with_iss_gain);

}  // namespace softservo::controllers
