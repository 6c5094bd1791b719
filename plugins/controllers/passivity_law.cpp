#include "controllers/passivity_law.hpp"

#include "controllers/passivity_params.hpp"
#include "controllers/robust_inverse.hpp"

namespace softservo::controllers {

PassivityGains read_passivity_gains(const Params& p, int m, int n, bool with_iss_gain) {
  if (m <= 0) throw ConfigError("damping", "the control law needs the task dimension m > 0");
  if (n <= 0 || n > m)
    throw ConfigError("damping", "the control law needs 0 < n ≤ m robot coordinates, got n = " + std::to_string(n) +
                                     " for m = " + std::to_string(m));
  const auto s = PassivitySettings::spec(with_iss_gain).read(p);
  PassivityGains g;
  g.damping = s.damping.expand(m, "damping");
  g.iss_gain = s.iss_gain;
  g.slope = s.slope;
  g.limit = s.limit.expand(m, "limit");
  g.max_velocity = s.limits.max_velocity.expand(n, "max_velocity");
  g.max_condition = s.limits.max_condition;
  return g;
}

PassivityLaw::PassivityLaw(const PassivityGains& gains, int m, int n)
    : gains_(gains),
      n_(n),
      potential_(gains.slope, gains.limit),
      limit_(gains.max_velocity),
      solver_(m, n, gains.max_condition) {
  resize(m);
}

void PassivityLaw::resize(int m) {
  p_ = Vector::Zero(m);
  grad_ = Vector::Zero(m);
  effort_ = Vector::Zero(m);
  reach_ = Vector::Zero(n_);
  projected_ = Vector::Zero(m);
}

void PassivityLaw::reset(int m) {
  if (m != p_.size()) {
    if (m != gains_.damping.size())
      throw Error("control law configured for m = " + std::to_string(gains_.damping.size()) +
                  ", reset with m = " + std::to_string(m));
    solver_.resize(m, n_);
  }
  resize(m);
}

void PassivityLaw::update(const ControlInput& in, ControlOutput& out) {
  if (!in.error.allFinite()) {  // nothing sensible to do: stand still, keep p
    out.u.setZero();
    out.p = p_;
    out.near_singular = false;
    return;
  }
  // H(Δη(t), p(t)): the state p that goes with this cycle's measurement.
  out.p = p_;
  out.energy = potential_.energy(in.error) + 0.5 * p_.squaredNorm();
  potential_.gradient(in.error, grad_);
  if (n_ != p_.size()) return update_least_squares(in, out);
  // p⁺ = (p − δt ∇U) ./ (1 + δt C)
  p_ = ((p_ - in.dt * grad_).array() / (1.0 + in.dt * gains_.damping.array())).matrix();
  effort_ = p_ - gains_.iss_gain * grad_;
  out.near_singular = robust_inverse(solver_, in.jacobian, effort_, out.u);
  const double kappa = limit_.apply(out.u);
  if (kappa < 1.0) p_ *= kappa;
}

// The force the robots can answer is P∇U = Â (Â⁺ ∇U): with the same damped
// Â⁺ as u's, so Â Â⁺ is the same symmetric matrix in ṗ and in η̇ = Â u and
// the cross terms of dH/dt cancel even where Â⁺ is damped.
void PassivityLaw::update_least_squares(const ControlInput& in, ControlOutput& out) {
  const bool damped_force = robust_inverse(solver_, in.jacobian, grad_, reach_);
  projected_.noalias() = in.jacobian * reach_;
  if (!projected_.allFinite()) projected_.setZero();
  // p⁺ = (p − δt P∇U) ./ (1 + δt C)
  p_ = ((p_ - in.dt * projected_).array() / (1.0 + in.dt * gains_.damping.array())).matrix();
  effort_ = p_ - gains_.iss_gain * grad_;
  out.near_singular = robust_inverse(solver_, in.jacobian, effort_, out.u) || damped_force;
  const double kappa = limit_.apply(out.u);
  if (kappa < 1.0) p_ *= kappa;
}

}  // namespace softservo::controllers
