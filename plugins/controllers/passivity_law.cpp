#include "controllers/passivity_law.hpp"

#include "controllers/passivity_params.hpp"
#include "controllers/robust_inverse.hpp"

namespace softservo::controllers {

PassivityGains read_passivity_gains(const Params& p, int m, bool with_iss_gain) {
  if (m <= 0) throw ConfigError("damping", "the control law needs the task dimension m > 0");
  const auto s = PassivitySettings::spec(with_iss_gain).read(p);
  PassivityGains g;
  g.damping = s.damping.expand(m, "damping");
  g.iss_gain = s.iss_gain;
  g.slope = s.slope;
  g.limit = s.limit.expand(m, "limit");
  g.max_velocity = s.limits.max_velocity.expand(m, "max_velocity");
  g.max_condition = s.limits.max_condition;
  return g;
}

PassivityLaw::PassivityLaw(const PassivityGains& gains, int m)
    : gains_(gains), potential_(gains.slope, gains.limit), limit_(gains.max_velocity), solver_(m, gains.max_condition) {
  resize(m);
}

void PassivityLaw::resize(int m) {
  p_ = Vector::Zero(m);
  grad_ = Vector::Zero(m);
  effort_ = Vector::Zero(m);
}

void PassivityLaw::reset(int m) {
  if (m != p_.size()) {
    if (m != gains_.damping.size())
      throw Error("control law configured for m = " + std::to_string(gains_.damping.size()) +
                  ", reset with m = " + std::to_string(m));
    solver_.resize(m);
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
  // p⁺ = (p − δt ∇U) ./ (1 + δt C)
  p_ = ((p_ - in.dt * grad_).array() / (1.0 + in.dt * gains_.damping.array())).matrix();
  effort_ = p_ - gains_.iss_gain * grad_;
  out.near_singular = robust_inverse(solver_, in.jacobian, effort_, out.u);
  const double kappa = limit_.apply(out.u);
  if (kappa < 1.0) p_ *= kappa;
}

}  // namespace softservo::controllers
