#include "estimators/online_estimator.hpp"

#include <algorithm>
#include <cmath>

namespace softservo::estimators {

namespace {

int checked_dim(const Context& ctx, const std::string& name) {
  if (ctx.task_dim <= 0) throw ConfigError("initial", name + " needs the task dimension m > 0");
  return ctx.task_dim;
}

}  // namespace

const SettingsSpec<OnlineSettings>& OnlineSettings::spec() {
  using S = OnlineSettings;
  static const auto spec = [] {
    SettingsSpec<S> s;
    s.include(&S::initial, InitialMatrixSettings::spec());
    s.field("filter_cutoff", &S::filter_cutoff).def(10.0).at_least(0.0).unit("Hz")
        .doc("cut-off of the first-order low-pass filter applied to both δη and δx (same "
             "filter, so they stay in phase); 0 disables filtering");
    s.field("min_step", &S::min_step).def(1e-9).at_least(0.0).unit("x unit")
        .doc("no update while the filtered ‖δx‖ is below this (the quotient δη/δx is then "
             "rounding noise)");
    s.field("dead_zone", &S::dead_zone).def(4.0).range(0.0, 1000.0)
        .doc("no update while the excitation (the larger of the filtered ‖δη‖ and ‖Â δx‖) "
             "is below this many times the noise measured in δη; 0 = off. Without noise it "
             "has no effect");
    s.field("noise_window", &S::noise_window).def(std::int64_t{250}).range(8, 100000)
        .doc("fresh samples of η over which its noise is measured (median of third "
             "differences of η's rate, the part the motion does not explain)");
    s.field("max_norm", &S::max_norm).def(0.0).at_least(0.0).unit("η unit / x unit")
        .doc("absolute bound on ‖Â‖_F: an update beyond it is not applied. 0 = 10 × ‖Â‖ when "
             "the initialisation phase hands over (10 × ‖Â(0)‖ for initial = \"given\" "
             "without one), none before");
    s.include(&S::phase, InitialisationSettings::spec());
    return s;
  }();
  return spec;
}

OnlineEstimator::OnlineEstimator(const Context& ctx, const OnlineSettings& s, const std::string& name)
    : m_(checked_dim(ctx, name)),
      period_(ctx.period),
      min_step_(s.min_step),
      dead_zone_(s.dead_zone),
      max_norm_given_(s.max_norm),
      initial_given_(s.initial.given()),
      A0_(estimators::initial_matrix(s.initial, m_, ctx.seed)),
      phase_(s.phase, m_, min_step_) {
  A_ = A0_;
  predicted_ = Vector::Zero(m_);
  flow_ = Vector::Zero(m_);
  deta_filter_.configure(m_, s.filter_cutoff, period_);
  dx_filter_.configure(m_, s.filter_cutoff, period_);
  noise_.configure(m_, s.noise_window);
}

void OnlineEstimator::reset(VectorCRef /*eta0*/, VectorCRef x0) {
  A_ = A0_;
  deta_filter_.clear();
  dx_filter_.clear();
  noise_.clear();
  phase_.reset(x0);
  flow_error_ = 0.0;
  noise_norm_ = 0.0;
  first_weight_ = 1.0;
  max_norm_ = max_norm_given_ > 0.0                                                      ? max_norm_given_
              : initial_given_ && phase_.kind() == InitialisationPhase::Kind::None ? 10.0 * A0_.norm()
                                                                                   : 0.0;
  last_step_ = RuleStep::Skipped;
  restart();
}

void OnlineEstimator::update(const EstimatorInput& in) {
  if (!in.deta.allFinite() || !in.dx.allFinite() || !in.x.allFinite() || !in.eta.allFinite()) {
    last_step_ = RuleStep::Skipped;
    return;
  }
  noise_.feed(in.eta, in.deta, in.x, A_);
  const Vector& deta_f = deta_filter_.filter(in.deta);
  const Vector& dx_f = dx_filter_.filter(in.dx);
  // The filter starts from its first sample (no ramp), so for its first
  // ~1/α cycles δη_f still carries that sample's unfiltered noise, √2 σ
  // (a difference of two noisy samples), with weight (1 − α)^n: the
  // steady-state gain alone would let those cycles through the dead zone.
  const double gain = std::max(noise_.filtered_noise_gain(deta_filter_.alpha()), std::sqrt(2.0) * first_weight_);
  first_weight_ *= 1.0 - deta_filter_.alpha();
  noise_norm_ = noise_.sigma().norm() * gain;
  // Flow error with the estimate the law used this cycle: ‖Â δx − δη‖ / δt.
  predicted_.noalias() = A_ * dx_f;
  flow_ = predicted_ - deta_f;
  flow_error_ = in.dt > 0.0 ? flow_.norm() / in.dt : 0.0;

  last_step_ = RuleStep::Skipped;
  const double step = dx_f.norm();
  if (!phase_.owns_estimate() && step >= min_step_ && step > 0.0) {
    const double excitation = std::max(deta_f.norm(), predicted_.norm());
    // Not during slow motion: that phase moves on purpose, persistently, and
    // its per-cycle flow (a few hundredths of a pixel) is below any pixel
    // noise, so the dead zone would stop B1 from learning at all; Γ's
    // averaging is what filters the noise there.
    const bool slow_motion = phase_.active() && phase_.kind() == InitialisationPhase::Kind::SlowMotion;
    const bool below_noise =
        !slow_motion && dead_zone_ > 0.0 && noise_norm_ > 0.0 && excitation < dead_zone_ * noise_norm_;
    const bool noise_unknown = dead_zone_ > 0.0 && waits_for_noise_estimate() && !noise_.measured();
    if (!below_noise && !noise_unknown) last_step_ = correct(deta_f, dx_f, max_norm_);
  }
  const bool moving = step >= std::max(min_step_, 1e-300);
  const double noise_flow = in.dt > 0.0 ? noise_norm_ / in.dt : 0.0;
  if (phase_.observe(in, A_, flow_error_, noise_flow, moving) && max_norm_given_ <= 0.0)
    max_norm_ = 10.0 * A_.norm();
}

std::vector<std::string> OnlineEstimator::log_columns() const {
  std::vector<std::string> names{"flow_error", "exploring", "updated", "noise"};
  for (auto& n : rule_log_columns()) names.push_back(n);
  return names;
}

void OnlineEstimator::log_values(VectorRef out) const {
  out(0) = flow_error_;
  out(1) = phase_.active() ? 1.0 : 0.0;
  out(2) = last_step_ == RuleStep::Updated ? 1.0 : last_step_ == RuleStep::Bounded ? 2.0 : 0.0;
  out(3) = noise_norm_;
  if (out.size() > 4) rule_log_values(out.tail(out.size() - 4));
}

}  // namespace softservo::estimators
