#include "estimators/initialisation_phase.hpp"

#include <softservo/angles.hpp>
#include <softservo/linalg.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace softservo::estimators {

namespace {

// The test motions' keys (B2): their steps and timing, and how a column the
// noise hides is handled.
void declare_test_motions(SettingsSpec<InitialisationSettings>& s) {
  using S = InitialisationSettings;
  s.field("test_step", &S::test_step)
      .def(Doubles{0.002})
      .above(0.0)
      .per_robot_coordinate()
      .unit("x unit")
      .doc("test_motions: amplitude of the ± move along each axis, one value or one per robot coordinate");
  s.field("test_time", &S::test_time)
      .def(0.7)
      .range_open_closed(0.0, 60.0)
      .unit("s")
      .doc(
          "test_motions: time per axis (moves and both holds) if the axes ran one after "
          "another; the speed is 4·test_step / (test_time − 2·test_hold). One axis's way back "
          "overlaps the next one's way out, so m axes take m·test_time − (m − 1)·(test_time − "
          "2·test_hold)/4");
  s.field("test_hold", &S::test_hold)
      .def(0.15)
      .range(0.0, 30.0)
      .unit("s")
      .doc(
          "test_motions: stop at +test_step and at −test_step for this long; η there is the mean "
          "over the hold's second half (the object settles, the camera catches up, noise averages)");
  s.field("min_snr", &S::min_snr)
      .def(3.0)
      .range(0.0, 1000.0)
      .doc(
          "test_motions: a column whose change η(+) − η(−), outside the span of the other columns', is below "
          "this many times its noise (the holds' standard errors) leaves Â provisional, and the test motions run "
          "again once the robot has moved relearn_steps test steps away; 0 = every column is taken as measured");
  s.field("relearn_steps", &S::relearn_steps)
      .def(0.0)
      .range(0.0, 1000.0)
      .unit("test steps")
      .doc(
          "test_motions: with a provisional Â, how far (on the farthest axis, in that axis's test_step) the "
          "robot goes before the test motions run again (3 for a task whose rest state hides a direction, as a "
          "straight beam about to buckle); 0 = never: the log's `provisional` only reports it");
  s.field("max_relearns", &S::max_relearns)
      .def(std::int64_t{3})
      .range(0, 100)
      .doc(
          "test_motions: how many times a provisional Â is measured again in one run (each time it is still "
          "provisional, the next is due relearn_steps on)");
}

}  // namespace

const SettingsSpec<InitialisationSettings>& InitialisationSettings::spec() {
  using S = InitialisationSettings;
  static const auto spec = [] {
    SettingsSpec<S> s;
    s.field("explore", &S::explore)
        .def("none")
        .one_of({"none", "slow_motion", "test_motions"})
        .doc(
            "initialisation phase (Appendix): none; slow_motion = command v_slow while updating "
            "until the flow error is small (B1); test_motions = small ± moves along each axis, held "
            "at each end, Â from central differences (B2)");
    s.field("v_slow", &S::v_slow)
        .def(Doubles{0.002})
        .per_robot_coordinate()
        .unit("x unit/s")
        .doc(
            "slow_motion: slow exploration velocity v_slow, one value or one per robot coordinate (test "
            "motions take their speed from test_time since broyden 1.1.0)");
    s.field("explore_frequency", &S::explore_frequency)
        .def(0.2)
        .at_least(0.0)
        .unit("Hz")
        .doc(
            "slow_motion: coordinate i follows v_slow_i·cos(2π f (1 + i/2) t), which excites "
            "every direction and stays near the start; 0 = the paper's constant v_slow");
    s.field("small_error", &S::small_error)
        .def(1.0)
        .above(0.0)
        .unit("η unit/s")
        .doc("slow_motion ends when the flow error ‖z − η̇‖ (z = Â ẋ, eq. 31) stays below this");
    s.field("explore_hold", &S::explore_hold)
        .def(1.0)
        .at_least(0.0)
        .unit("s")
        .doc("slow_motion: how long the flow error must stay below small_error");
    s.field("explore_timeout", &S::explore_timeout)
        .def(30.0)
        .above(0.0)
        .unit("s")
        .doc("the initialisation phase hands over to the control law after this, converged or not");
    declare_test_motions(s);
    return s;
  }();
  return spec;
}

InitialisationPhase::InitialisationPhase(const InitialisationSettings& s, int m, int n, double min_step)
    : n_(n), min_step_(std::max(min_step, 1e-300)) {
  kind_ = s.explore == "slow_motion" ? Kind::SlowMotion : s.explore == "test_motions" ? Kind::TestMotions : Kind::None;
  v_slow_ = s.v_slow.expand(n_, "v_slow");
  test_step_ = s.test_step.expand(n_, "test_step");
  explore_frequency_ = s.explore_frequency;
  small_error_ = s.small_error;
  explore_hold_ = s.explore_hold;
  explore_timeout_ = s.explore_timeout;
  test_time_ = s.test_time;
  test_hold_ = s.test_hold;
  min_snr_ = s.min_snr;
  relearn_steps_ = s.relearn_steps;
  max_relearns_ = s.max_relearns;
  if (kind_ == Kind::TestMotions && !(test_time_ > 2.0 * test_hold_))
    throw ConfigError("test_time", "test_time (" + std::to_string(test_time_) + " s) must exceed 2 × test_hold (" +
                                       std::to_string(test_hold_) + " s), or no time is left to move");
  // four step lengths per axis: out to +step, across to −step, back to the start
  test_speed_ = (4.0 / (test_time_ - 2.0 * test_hold_)) * test_step_.cwiseAbs();
  x_start_ = Vector::Zero(n_);
  eta_plus_ = Vector::Zero(m);
  eta_minus_ = Vector::Zero(m);
  eta_sum_ = Vector::Zero(m);
  eta_ref_ = Vector::Zero(m);
  sigma_ = eta_last_ = noise_plus_ = noise_minus_ = Vector::Zero(m);
  centre_ = Vector::Zero(n_);
  change_ = basis_ = Matrix::Zero(m, n_);
  column_noise_ = Vector::Zero(n_);
  residual_ = Vector::Zero(m);
}

void InitialisationPhase::reset(VectorCRef x0) {
  active_ = kind_ != Kind::None;
  start_t_ = -1.0;
  below_since_t_ = -1.0;
  t_now_ = 0.0;
  axis_ = 0;
  returning_axis_ = -1;
  start_leg(Leg::Plus, 0.0);
  x_start_ = x0;
  centre_ = x0;
  change_.setZero();
  column_noise_.setZero();
  provisional_ = false;
  weakest_snr_ = std::numeric_limits<double>::infinity();
}

// An angle's sample is taken on the reference's side of the seam (the
// reference plus the short way to it); off the seam that is the sample
// itself, so the mean is the plain one, bit for bit.
void InitialisationPhase::add_held(VectorCRef eta) {
  if (held_ == 0) eta_ref_ = eta;
  for (Eigen::Index i = 0; i < eta.size(); ++i) {
    double value = eta(i);
    if (i < periods_.size() && periods_(i) > 0.0) {
      const double short_way = wrapped_difference(eta(i), eta_ref_(i), periods_(i));
      if (short_way != eta(i) - eta_ref_(i)) value = eta_ref_(i) + short_way;
    }
    eta_sum_(i) += value;
  }
  // A camera slower than the loop repeats its frame: the mean's noise is
  // σ̂ over √(the frames), not √(the cycles).
  if (held_ == 0 || eta != eta_last_) ++fresh_held_;
  eta_last_ = eta;
}

void InitialisationPhase::mean_held(Vector& out) const { out = eta_sum_ / held_; }

void InitialisationPhase::held_noise(Vector& out) const {
  // σ̂ per frame from the estimator's noise measurement (third differences
  // over its whole window): a hold's own spread rests on a handful of
  // frames (two in a 0.15 s hold's second half at 30 fps).
  out = sigma_.cwiseAbs2() / std::max(1, fresh_held_);
}

bool InitialisationPhase::wants_relearn(VectorCRef x) const {
  if (!provisional_ || active_ || !(relearn_steps_ > 0.0)) return false;
  for (Eigen::Index j = 0; j < x.size() && j < test_step_.size(); ++j)
    if (std::fabs(x(j) - centre_(j)) >= relearn_steps_ * std::fabs(test_step_(j))) return true;
  return false;
}

bool InitialisationPhase::finish() {
  active_ = false;
  return true;
}

bool InitialisationPhase::observe(const EstimatorInput& in, Matrix& A, double flow_error, double noise_flow,
                                  bool moving) {
  t_now_ = in.t;
  if (!active_) return false;
  if (start_t_ < 0.0) {
    start_t_ = in.t;
    leg_start_t_ = in.t;
    x_start_ = in.x;
    centre_ = in.x;
  }
  const bool ended = kind_ == Kind::TestMotions ? observe_test_motions(in, A)
                                                : observe_slow_motion(in, flow_error, noise_flow, moving);
  if (ended) return true;
  if (in.t - start_t_ >= explore_timeout_) return finish();
  return false;
}

bool InitialisationPhase::observe_slow_motion(const EstimatorInput& in, double flow_error, double noise_flow,
                                              bool moving) {
  if (moving && flow_error < small_error_ + noise_flow) {
    if (below_since_t_ < 0.0) below_since_t_ = in.t;
    if (in.t - below_since_t_ >= explore_hold_) return finish();
  } else {
    below_since_t_ = -1.0;
  }
  return false;
}

void InitialisationPhase::start_leg(Leg next, double t) {
  leg_ = next;
  leg_start_t_ = t;
  eta_sum_.setZero();
  fresh_held_ = 0;
  x_sum_ = 0.0;
  held_ = 0;
}

void InitialisationPhase::reach_end(const EstimatorInput& in, Leg hold, Leg next, Vector& eta_end, double& x_end) {
  if (test_hold_ > 0.0) {
    start_leg(hold, in.t);
  } else {  // no hold: this cycle's η is the end point
    eta_end = in.eta;
    x_end = in.x(axis_);
    start_leg(next, in.t);
  }
}

bool InitialisationPhase::hold(const EstimatorInput& in) {
  if (in.t - leg_start_t_ >= 0.5 * test_hold_) {
    add_held(in.eta);
    x_sum_ += in.x(axis_);
    ++held_;
  }
  return held_ > 0 && in.t - leg_start_t_ >= test_hold_ * (1.0 - 1e-9);
}

void InitialisationPhase::close_axis(const EstimatorInput& in, Matrix& A) {
  const double span = x_plus_ - x_minus_;
  if (std::fabs(span) >= min_step_) {
    wrapped_difference(eta_plus_, eta_minus_, periods_, eta_sum_);
    A.col(axis_) = eta_sum_ / span;
    change_.col(axis_) = eta_sum_;
    column_noise_(axis_) = std::sqrt((noise_plus_ + noise_minus_).sum());
  }
  noise_plus_.setZero();  // an end reached without a hold has none
  noise_minus_.setZero();
  if (axis_ + 1 == n_) judge_columns();
  if (axis_ + 1 < n_) {  // home while the next axis goes out
    returning_axis_ = axis_;
    ++axis_;
    x_start_(axis_) = in.x(axis_);
    start_leg(Leg::Plus, in.t);
  } else {
    start_leg(Leg::Back, in.t);
  }
}

void InitialisationPhase::judge_columns() {
  // What sets Â's sign of det and its smallest singular value is each
  // column's part outside the span of the others, not its length: beam_s_bend's
  // push column is 30° from its lift column, so a third of its length in
  // noise turns it across. Each column's change is projected off an
  // orthonormal basis of the others' (modified Gram–Schmidt; a column not
  // measured, zero, adds none) and that remainder is judged against the
  // column's noise. Without a hold (or a noise-free camera) the noise is 0
  // and the column is resolved, whatever its size.
  for (int j = 0; j < n_; ++j) {
    if (!(column_noise_(j) > 0.0)) continue;
    int basis = 0;
    for (int i = 0; i < n_; ++i) {
      if (i == j) continue;
      residual_ = change_.col(i);
      for (int b = 0; b < basis; ++b) residual_ -= basis_.col(b).dot(residual_) * basis_.col(b);
      const double norm = residual_.norm();
      if (norm > 1e-12 * change_.col(i).norm() && norm > 0.0) basis_.col(basis++) = residual_ / norm;
    }
    residual_ = change_.col(j);
    for (int b = 0; b < basis; ++b) residual_ -= basis_.col(b).dot(residual_) * basis_.col(b);
    const double snr = residual_.norm() / column_noise_(j);
    weakest_snr_ = std::min(weakest_snr_, snr);
    if (snr < min_snr_) provisional_ = true;
  }
}

bool InitialisationPhase::step_leg(const EstimatorInput& in, Matrix& A) {
  const double step = std::fabs(test_step_(axis_));
  const double d = in.x(axis_) - x_start_(axis_);
  switch (leg_) {
    case Leg::Plus:
      if (d >= step && returning_axis_ < 0) reach_end(in, Leg::HoldPlus, Leg::Minus, eta_plus_, x_plus_);
      break;
    case Leg::HoldPlus:
      if (hold(in)) {
        mean_held(eta_plus_);
        held_noise(noise_plus_);
        x_plus_ = x_sum_ / held_;
        start_leg(Leg::Minus, in.t);
      }
      break;
    case Leg::Minus:
      if (d <= -step) reach_end(in, Leg::HoldMinus, Leg::Back, eta_minus_, x_minus_);
      break;
    case Leg::HoldMinus:
      if (hold(in)) {
        mean_held(eta_minus_);
        held_noise(noise_minus_);
        x_minus_ = x_sum_ / held_;
        close_axis(in, A);
      }
      break;
    case Leg::Back:  // the last axis: home, then hand over
      return d >= 0.0;
  }
  return false;
}

bool InitialisationPhase::observe_test_motions(const EstimatorInput& in, Matrix& A) {
  const double step = std::fabs(test_step_(axis_));
  const double speed = test_speed_(axis_);
  const double leg_duration = leg_ == Leg::Minus                       ? 2.0 * step / speed
                              : leg_ == Leg::Plus || leg_ == Leg::Back ? step / speed
                                                                       : test_hold_;
  // the previous axis is home (overshoot by one cycle, as every leg's end)
  if (returning_axis_ >= 0 && in.x(returning_axis_) - x_start_(returning_axis_) >= 0.0) returning_axis_ = -1;
  bool next_axis = step_leg(in, A);
  // A robot that does not follow (blocked, limited) must not stall the run:
  // keep this column of Â(0) and go on.
  if (in.t - leg_start_t_ > 5.0 * leg_duration + 1.0) next_axis = true;
  if (next_axis) {
    ++axis_;
    returning_axis_ = -1;
    start_leg(Leg::Plus, in.t);
    x_start_ = in.x;
    if (axis_ >= n_) return finish();
  }
  return false;
}

bool InitialisationPhase::command(VectorRef u) const {
  if (!active_) return false;
  u.setZero();
  if (kind_ == Kind::SlowMotion) {
    const double tau = start_t_ < 0.0 ? 0.0 : t_now_ - start_t_;
    for (int i = 0; i < n_; ++i) {
      const double shape =
          explore_frequency_ > 0.0 ? std::cos(2.0 * M_PI * explore_frequency_ * (1.0 + 0.5 * i) * tau) : 1.0;
      u(i) = v_slow_(i) * shape;
    }
  } else if (leg_ == Leg::Plus || leg_ == Leg::Minus || leg_ == Leg::Back) {
    u(axis_) = leg_ == Leg::Minus ? -test_speed_(axis_) : test_speed_(axis_);
    if (returning_axis_ >= 0) u(returning_axis_) = test_speed_(returning_axis_);
  }
  return true;
}

}  // namespace softservo::estimators
