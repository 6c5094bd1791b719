#include "estimators/broyden_estimator.hpp"

#include "estimators/matrix_param.hpp"

#include <softservo/linalg.hpp>
#include <softservo/settings.hpp>

#include <cmath>
#include <random>

namespace softservo::estimators {

namespace {


// Per-component random stream: the task seed mixed with a fixed tag, so two
// components with the same seed do not draw the same numbers.
std::uint64_t stream_seed(std::uint64_t seed) { return seed * 0x9E3779B97F4A7C15ull + 0xB7D0'1DE5ull; }

struct BroydenOptions {
  double gain;
  std::string initial;
  std::optional<Rows> matrix;
  double init_scale;
  double filter_cutoff;
  double min_step;
  double max_correction;
  std::string explore;
  PerCoordinate v_slow;
  double explore_frequency;
  double small_error;
  double explore_hold;
  double explore_timeout;
  PerCoordinate test_step;
  static const SettingsSpec<BroydenOptions>& spec();
};

}  // namespace

const SettingsSpec<BroydenOptions>& BroydenOptions::spec() {
  using S = BroydenOptions;
  static const auto spec = [] {
    SettingsSpec<S> s;
    s.field("gain", &S::gain).def(0.01).range_open_closed(0.0, 1.0)
          .doc("Broyden gain Γ of eq. (9): 1 = follow each observation fully, small = smooth, "
               "noise-rejecting estimate (the paper uses 0.01)");
    s.field("initial", &S::initial).def("identity").one_of({"identity", "given", "random"})
          .doc("initial matrix Â(0): init_scale·I, the `matrix` parameter (a priori knowledge, B2), "
               "or uniform random entries in [-init_scale, init_scale] from the task seed (B1)");
    s.field("matrix", &S::matrix).unit("η unit / x unit")
          .doc("Â(0) when initial = \"given\": m rows of m numbers, row-major");
    s.field("init_scale", &S::init_scale).def(1.0).above(0.0).unit("η unit / x unit")
          .doc("scale of the identity or random initial matrix");
    s.field("filter_cutoff", &S::filter_cutoff).def(10.0).at_least(0.0).unit("Hz")
          .doc("cut-off of the first-order low-pass filter applied to both δη and δx (same filter, "
               "so they stay in phase); 0 disables filtering");
    s.field("min_step", &S::min_step).def(1e-9).at_least(0.0).unit("x unit")
          .doc("no update while the filtered ‖δx‖ is below this (the quotient of eq. 9 is then noise)");
    s.field("max_correction", &S::max_correction).def(0.1).above(0.0)
          .doc("bound on one update's correction, as a fraction of ‖Â‖_F (guards the small-δx / "
               "large-δη case)");
    s.field("explore", &S::explore).def("none").one_of({"none", "slow_motion", "test_motions"})
          .doc("initialisation phase (Appendix): none; slow_motion = command v_slow while updating "
               "until the flow error is small (B1); test_motions = small ± moves along each axis, "
               "Â from central differences (B2)");
    s.field("v_slow", &S::v_slow).def(Doubles{0.002}).unit("x unit/s")
          .doc("slow exploration velocity v_slow, one value or one per coordinate; also the speed "
               "of the test motions");
    s.field("explore_frequency", &S::explore_frequency).def(0.2).at_least(0.0).unit("Hz")
          .doc("slow_motion: coordinate i follows v_slow_i·cos(2π f (1 + i/2) t), which excites "
               "every direction and stays near the start; 0 = the paper's constant v_slow");
    s.field("small_error", &S::small_error).def(1.0).above(0.0).unit("η unit/s")
          .doc("slow_motion ends when the flow error ‖z − η̇‖ (z = Â ẋ, eq. 31) stays below this");
    s.field("explore_hold", &S::explore_hold).def(1.0).at_least(0.0).unit("s")
          .doc("slow_motion: how long the flow error must stay below small_error");
    s.field("explore_timeout", &S::explore_timeout).def(30.0).above(0.0).unit("s")
          .doc("the initialisation phase hands over to the control law after this, converged or not");
    s.field("test_step", &S::test_step).def(Doubles{0.002}).above(0.0).unit("x unit")
          .doc("test_motions: amplitude of the ± move along each axis, one value or one per coordinate");
    return s;
  }();
  return spec;
}

std::vector<ParamSpec> BroydenEstimator::params() { return BroydenOptions::spec().params(); }

BroydenEstimator::BroydenEstimator(const Context& ctx) : m_(ctx.task_dim), period_(ctx.period) {
  if (m_ <= 0) throw ConfigError("gain", "broyden needs the task dimension m > 0");
  const auto c = ctx.params.as<BroydenOptions>();
  settings_.gain = c.gain;
  settings_.min_step = c.min_step;
  settings_.max_correction = c.max_correction;
  cutoff_hz_ = c.filter_cutoff;

  const double scale = c.init_scale;
  if (c.initial == "given") {
    if (!c.matrix) throw ConfigError("matrix", "initial = \"given\" needs `matrix` (m rows of m numbers)");
    A0_ = matrix_from_rows(*c.matrix, m_, m_, "matrix");
  } else if (c.initial == "random") {
    std::mt19937_64 rng(stream_seed(ctx.seed));
    std::uniform_real_distribution<double> uniform(-scale, scale);
    A0_.resize(m_, m_);
    for (int i = 0; i < m_; ++i)
      for (int j = 0; j < m_; ++j) A0_(i, j) = uniform(rng);
  } else {
    A0_ = scale * Matrix::Identity(m_, m_);
  }

  explore_ = c.explore == "slow_motion" ? Explore::SlowMotion
             : c.explore == "test_motions" ? Explore::TestMotions
                                           : Explore::None;
  v_slow_ = c.v_slow.expand(m_, "v_slow");
  test_step_ = c.test_step.expand(m_, "test_step");
  explore_frequency_ = c.explore_frequency;
  small_error_ = c.small_error;
  explore_hold_ = c.explore_hold;
  explore_timeout_ = c.explore_timeout;
  if (explore_ == Explore::TestMotions)
    for (int j = 0; j < m_; ++j)
      if (v_slow_(j) == 0.0 || test_step_(j) == 0.0)
        throw ConfigError(v_slow_(j) == 0.0 ? "v_slow" : "test_step",
                          "test_motions needs a non-zero v_slow and test_step on every axis");

  A_ = A0_;
  innovation_ = Vector::Zero(m_);
  flow_ = Vector::Zero(m_);
  x_start_ = Vector::Zero(m_);
  eta_plus_ = Vector::Zero(m_);
  eta_minus_ = Vector::Zero(m_);
  deta_filter_.configure(m_, cutoff_hz_, period_);
  dx_filter_.configure(m_, cutoff_hz_, period_);
}

void BroydenEstimator::reset(VectorCRef /*eta0*/, VectorCRef x0) {
  A_ = A0_;
  deta_filter_.clear();
  dx_filter_.clear();
  exploring_ = explore_ != Explore::None;
  explore_start_t_ = -1.0;
  below_since_t_ = -1.0;
  axis_ = 0;
  leg_ = Leg::Plus;
  x_start_ = x0;
  flow_error_ = 0.0;
  last_step_ = BroydenStep::SkippedSmallStep;
}

void BroydenEstimator::update(const EstimatorInput& in) {
  t_now_ = in.t;
  if (!in.deta.allFinite() || !in.dx.allFinite() || !in.x.allFinite() || !in.eta.allFinite()) {
    last_step_ = BroydenStep::SkippedNonFinite;
    return;
  }
  const Vector& deta_f = deta_filter_.filter(in.deta);
  const Vector& dx_f = dx_filter_.filter(in.dx);
  // Flow error with the estimate the law used this cycle: ‖Â δx − δη‖ / δt.
  flow_.noalias() = A_ * dx_f;
  flow_ -= deta_f;
  flow_error_ = in.dt > 0.0 ? flow_.norm() / in.dt : 0.0;

  if (exploring_ && explore_start_t_ < 0.0) {
    explore_start_t_ = in.t;
    leg_start_t_ = in.t;
    x_start_ = in.x;
  }
  if (exploring_ && explore_ == Explore::TestMotions) {
    last_step_ = BroydenStep::SkippedSmallStep;
    update_test_motions(in);
    return;
  }
  last_step_ = broyden_update(A_, deta_f, dx_f, settings_, innovation_);
  if (exploring_ && explore_ == Explore::SlowMotion) update_slow_motion(in);
}

void BroydenEstimator::update_slow_motion(const EstimatorInput& in) {
  const bool moving = dx_filter_.value().norm() >= std::max(settings_.min_step, 1e-300);
  if (moving && flow_error_ < small_error_) {
    if (below_since_t_ < 0.0) below_since_t_ = in.t;
    if (in.t - below_since_t_ >= explore_hold_) finish_exploration();
  } else {
    below_since_t_ = -1.0;
  }
  if (in.t - explore_start_t_ >= explore_timeout_) finish_exploration();
}

void BroydenEstimator::update_test_motions(const EstimatorInput& in) {
  const double step = std::fabs(test_step_(axis_));
  const double d = in.x(axis_) - x_start_(axis_);
  const double leg_duration = step / std::fabs(v_slow_(axis_)) * (leg_ == Leg::Minus ? 2.0 : 1.0);
  bool next_axis = false;
  switch (leg_) {
    case Leg::Plus:
      if (d >= step) {
        eta_plus_ = in.eta;
        x_plus_ = in.x(axis_);
        leg_ = Leg::Minus;
        leg_start_t_ = in.t;
      }
      break;
    case Leg::Minus:
      if (d <= -step) {
        eta_minus_ = in.eta;
        x_minus_ = in.x(axis_);
        leg_ = Leg::Back;
        leg_start_t_ = in.t;
      }
      break;
    case Leg::Back:
      if (d >= 0.0) {
        const double denom = x_plus_ - x_minus_;
        if (std::fabs(denom) >= std::max(settings_.min_step, 1e-300))
          A_.col(axis_) = (eta_plus_ - eta_minus_) / denom;
        next_axis = true;
      }
      break;
  }
  // A robot that does not follow (blocked, limited) must not stall the run:
  // keep this column of Â(0) and go on.
  if (in.t - leg_start_t_ > 5.0 * leg_duration + 1.0) next_axis = true;
  if (next_axis) {
    ++axis_;
    leg_ = Leg::Plus;
    leg_start_t_ = in.t;
    x_start_ = in.x;
    if (axis_ >= m_) finish_exploration();
  }
  if (in.t - explore_start_t_ >= explore_timeout_) finish_exploration();
}

bool BroydenEstimator::exploring(VectorRef u) {
  if (!exploring_) return false;
  u.setZero();
  if (explore_ == Explore::SlowMotion) {
    const double tau = explore_start_t_ < 0.0 ? 0.0 : t_now_ - explore_start_t_;
    for (int i = 0; i < m_; ++i) {
      const double shape =
          explore_frequency_ > 0.0 ? std::cos(2.0 * M_PI * explore_frequency_ * (1.0 + 0.5 * i) * tau) : 1.0;
      u(i) = v_slow_(i) * shape;
    }
  } else {
    const double speed = std::fabs(v_slow_(axis_));
    u(axis_) = leg_ == Leg::Minus ? -speed : speed;
  }
  return true;
}

std::vector<std::string> BroydenEstimator::log_columns() const { return {"flow_error", "exploring", "updated"}; }

void BroydenEstimator::log_values(VectorRef out) const {
  out(0) = flow_error_;
  out(1) = exploring_ ? 1.0 : 0.0;
  out(2) = last_step_ == BroydenStep::Updated ? 1.0 : last_step_ == BroydenStep::Bounded ? 2.0 : 0.0;
}

}  // namespace softservo::estimators
