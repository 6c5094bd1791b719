#include "estimators/online_estimator.hpp"

#include "estimators/snr_weight.hpp"

#include <algorithm>
#include <cmath>

namespace softservo::estimators {

namespace {

// Time constant of B1's averaged flow error, s: short against the slow
// motion's turning (0.2 Hz), long against a 30 fps camera's frames.
constexpr double kFlowAverage = 0.25;
// Fresh samples of η before the dead zone trusts σ̂ (0.27 s of a 30 fps camera).
constexpr int kNoiseSamples = 8;

int checked_dim(const Context& ctx, const std::string& name) {
  if (ctx.task_dim <= 0) throw ConfigError("initial", name + " needs the task dimension m > 0");
  if (ctx.robot_coordinates() > ctx.task_dim)
    throw ConfigError("initial",
                      name + " needs n ≤ m robot coordinates, got n = " + std::to_string(ctx.robot_coordinates()) +
                          " for m = " + std::to_string(ctx.task_dim));
  return ctx.task_dim;
}

}  // namespace

const SettingsSpec<OnlineSettings>& OnlineSettings::spec() {
  using S = OnlineSettings;
  static const auto spec = [] {
    SettingsSpec<S> s;
    s.include(&S::initial, InitialMatrixSettings::spec());
    s.field("filter_cutoff", &S::filter_cutoff)
        .def(10.0)
        .at_least(0.0)
        .unit("Hz")
        .doc(
            "cut-off of the first-order low-pass filter applied to both δη and δx (same "
            "filter, so they stay in phase); 0 disables filtering");
    s.field("min_step", &S::min_step)
        .def(1e-9)
        .at_least(0.0)
        .unit("x unit")
        .doc(
            "no update while the filtered ‖δx‖ is below this (the quotient δη/δx is then "
            "rounding noise)");
    s.field("dead_zone", &S::dead_zone)
        .def(4.0)
        .range(0.0, 1000.0)
        .doc(
            "no update while the excitation (the larger of the filtered ‖δη‖ and ‖Â δx‖) "
            "is below this many times the noise measured in δη; 0 = off. Without noise it "
            "has no effect");
    s.field("secant_horizon", &S::secant_horizon)
        .def(1.0)
        .range(0.0, 60.0)
        .unit("s")
        .doc(
            "under noise, pairs the dead zone refuses are summed into one secant over up to "
            "this long, applied once it clears the dead zone, or at the end of it with the weight "
            "(signal / (dead_zone × noise))² (docs/methods.md); 0 = refused pairs are dropped");
    s.field("noise_window", &S::noise_window)
        .def(std::int64_t{250})
        .range(8, 100000)
        .doc(
            "fresh samples of η over which its noise is measured (median of third "
            "differences of η's rate, the part the motion does not explain)");
    s.field("max_norm", &S::max_norm)
        .def(0.0)
        .at_least(0.0)
        .unit("η unit / x unit")
        .doc(
            "absolute bound on ‖Â‖_F: an update beyond it is not applied. 0 = 10 × ‖Â‖ when "
            "the initialisation phase hands over (10 × ‖Â(0)‖ for initial = \"given\" "
            "without one), none before");
    s.include(&S::phase, InitialisationSettings::spec());
    return s;
  }();
  return spec;
}

OnlineEstimator::OnlineEstimator(const Context& ctx, const OnlineSettings& s, const std::string& name)
    : m_(checked_dim(ctx, name)),
      n_(ctx.robot_coordinates()),
      period_(ctx.period),
      min_step_(s.min_step),
      dead_zone_(s.dead_zone),
      max_norm_given_(s.max_norm),
      secant_cycles_max_(std::max(1, static_cast<int>(std::lround(s.secant_horizon / ctx.period)))),
      initial_given_(s.initial.given()),
      A0_(estimators::initial_matrix(s.initial, m_, n_, ctx.seed)),
      phase_(s.phase, m_, n_, min_step_) {
  A_ = A0_;
  predicted_ = Vector::Zero(m_);
  flow_ = Vector::Zero(m_);
  secant_deta_ = Vector::Zero(m_);
  secant_dx_ = Vector::Zero(A0_.cols());
  predicted_secant_ = Vector::Zero(m_);
  flow_average_ = Vector::Zero(m_);
  deta_filter_.configure(m_, s.filter_cutoff, period_);
  dx_filter_.configure(n_, s.filter_cutoff, period_);
  noise_.configure(m_, n_, s.noise_window);
  noise_.set_periods(ctx.eta_periods);
  phase_.set_periods(ctx.eta_periods);
}

void OnlineEstimator::reset(VectorCRef /*eta0*/, VectorCRef x0) {
  A_ = A0_;
  deta_filter_.clear();
  dx_filter_.clear();
  noise_.clear();
  phase_.reset(x0);
  flow_error_ = 0.0;
  noise_norm_ = 0.0;
  level_noise_ = 0.0;
  first_weight_ = 1.0;
  max_norm_ = max_norm_given_ > 0.0                                                ? max_norm_given_
              : initial_given_ && phase_.kind() == InitialisationPhase::Kind::None ? 10.0 * A0_.norm()
                                                                                   : 0.0;
  last_step_ = RuleStep::Skipped;
  last_weight_ = 0.0;
  relearns_left_ = phase_.max_relearns();
  clear_secant();
  flow_average_.setZero();
  restart();
}

bool OnlineEstimator::relearn(VectorCRef /*eta*/, VectorCRef x) {
  if (phase_.kind() == InitialisationPhase::Kind::None) return false;
  // What the rule has gathered belongs to the estimate that stopped
  // predicting the motion: it starts afresh from what the phase measures.
  phase_.reset(x);
  clear_secant();
  flow_average_.setZero();
  restart();
  return true;
}

void OnlineEstimator::clear_secant() {
  secant_deta_.setZero();
  secant_dx_.setZero();
  secant_cycles_ = 0;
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
  level_noise_ = noise_.sigma().norm() * noise_.level_noise_gain(deta_filter_.alpha());
  // Flow error with the estimate the law used this cycle: ‖Â δx − δη‖ / δt.
  predicted_.noalias() = A_ * dx_f;
  flow_ = predicted_ - deta_f;
  flow_error_ = in.dt > 0.0 ? flow_.norm() / in.dt : 0.0;

  last_step_ = RuleStep::Skipped;
  const double step = dx_f.norm();
  // Not during slow motion: that phase moves on purpose, persistently, and
  // its per-cycle flow (a few hundredths of a pixel) is below any pixel
  // noise, so the dead zone would stop B1 from learning at all; Γ's
  // averaging is what filters the noise there.
  const bool slow_motion = phase_.active() && phase_.kind() == InitialisationPhase::Kind::SlowMotion;
  // Nor while the filter's first sample still weighs in: it started from a
  // raw δη (y = δη, no ramp), and a sum keeps 1/α of it, far above the
  // level noise that bounds a sum otherwise.
  if (phase_.owns_estimate() || slow_motion || dead_zone_ <= 0.0 || first_weight_ > 1e-3) clear_secant();
  if (!phase_.owns_estimate()) correct_from_secant(deta_f, dx_f, slow_motion);
  const bool moving = step >= std::max(min_step_, 1e-300);
  // B1 judges the flow error averaged over kFlowAverage (the vector, so
  // noise, a difference of levels, averages out while a wrong Â's error,
  // systematic, stays), above the noise left in that average: the level
  // noise over the averaging time. One cycle's flow error under 1 px of
  // noise is ~35 px/s, far above any criterion; the average's floor, ~1.
  double flow_floor = 0.0;
  if (in.dt > 0.0) {
    const double beta = 1.0 - std::exp(-in.dt / kFlowAverage);
    flow_average_ += beta * (flow_ / in.dt - flow_average_);
    flow_floor = 2.0 * beta / in.dt * level_noise_;
  }
  phase_.note_noise(noise_.sigma());
  if (phase_.observe(in, A_, flow_average_.norm(), flow_floor, moving) && max_norm_given_ <= 0.0)
    max_norm_ = 10.0 * A_.norm();
  // A provisional Â (a column the test motions did not resolve above the
  // noise) is measured again once the robot has taken the object elsewhere.
  if (relearns_left_ > 0 && phase_.wants_relearn(in.x)) {
    --relearns_left_;
    relearn(in.eta, in.x);
  }
}

void OnlineEstimator::correct_from_secant(const Vector& deta_f, const Vector& dx_f, bool slow_motion) {
  // A cycle without motion ends the secant: η moving while the robot stands
  // still (the object settling, a disturbance) is not the robot's doing.
  if (!(dx_f.norm() >= min_step_) || dx_f.norm() == 0.0) {
    clear_secant();
    return;
  }
  if (secant_cycles_ >= secant_cycles_max_) {  // too old: the plant may have moved on
    correct_weighted(slow_motion);
    clear_secant();
  }
  secant_deta_ += deta_f;
  secant_dx_ += dx_f;
  ++secant_cycles_;
  const double step = secant_dx_.norm();
  if (!(step >= min_step_ && step > 0.0)) return;
  // One cycle's pair carries ν; a sum of several is a difference of two
  // filtered levels, whose noise is at most level_noise_gain · σ.
  const double noise = secant_cycles_ == 1 ? noise_norm_ : std::max(noise_norm_, level_noise_);
  predicted_secant_.noalias() = A_ * secant_dx_;
  const double excitation = std::max(secant_deta_.norm(), predicted_secant_.norm());
  const bool below_noise = !slow_motion && dead_zone_ > 0.0 && noise > 0.0 && excitation < dead_zone_ * noise;
  const bool noise_unknown = dead_zone_ > 0.0 && (!noise_.measured() || noise_.fresh_samples() < kNoiseSamples);
  if (below_noise || noise_unknown) return;
  last_weight_ = 1.0;
  last_step_ = correct(secant_deta_, secant_dx_, max_norm_, secant_cycles_, 1.0);
  clear_secant();
}

void OnlineEstimator::correct_weighted(bool slow_motion) {
  // Only a secant the dead zone held back for its whole horizon comes here;
  // without noise (or before it is measured) nothing was held back. A
  // one-cycle "secant" (secant_horizon = 0) is one noisy pair: dropped, as before.
  if (secant_cycles_ < 2) return;
  if (slow_motion || dead_zone_ <= 0.0 || !noise_.measured() || noise_.fresh_samples() < kNoiseSamples) return;
  const double step = secant_dx_.norm();
  const double noise = secant_cycles_ == 1 ? noise_norm_ : std::max(noise_norm_, level_noise_);
  if (!(step >= min_step_ && step > 0.0) || !(noise > 0.0)) return;
  predicted_secant_.noalias() = A_ * secant_dx_;
  const double w = snr_weight(predicted_secant_.norm(), noise, dead_zone_);
  if (!(w > 0.0)) return;
  last_weight_ = w;
  last_step_ = correct(secant_deta_, secant_dx_, max_norm_, secant_cycles_, w);
}

std::vector<std::string> OnlineEstimator::log_columns() const {
  std::vector<std::string> names{"flow_error", "exploring", "updated", "noise", "weight", "provisional", "snr"};
  for (auto& n : rule_log_columns()) names.push_back(n);
  return names;
}

void OnlineEstimator::log_values(VectorRef out) const {
  out(0) = flow_error_;
  out(1) = phase_.active() ? 1.0 : 0.0;
  out(2) = last_step_ == RuleStep::Updated ? 1.0 : last_step_ == RuleStep::Bounded ? 2.0 : 0.0;
  out(3) = noise_norm_;
  out(4) = last_weight_;
  out(5) = phase_.provisional() ? 1.0 : 0.0;
  out(6) = phase_.weakest_snr();
  if (out.size() > 7) rule_log_values(out.tail(out.size() - 7));
}

}  // namespace softservo::estimators
