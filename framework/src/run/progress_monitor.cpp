#include "run/progress_monitor.hpp"

#include "softservo/angles.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace softservo::host {

void ProgressMonitor::configure(const ProgressSettings& s, const Vector& tolerance, const Vector& periods, double dt,
                                bool can_relearn) {
  s_ = s;
  can_relearn_ = can_relearn;
  window_cycles_ = std::max(1, static_cast<int>(std::lround(s.window / dt)));
  const auto m = tolerance.size();
  tol_ = tolerance;
  periods_ = periods.size() == m ? periods : Vector::Zero(m);
  predicted_ = measured_ = eta_start_ = eta_prev_ = eta_prev2_ = scratch_ = sum_p_ = sum_d_ = Vector::Zero(m);
  previous_error_ = -1.0;
  events_.clear();
  events_.reserve(static_cast<std::size_t>(s.max_actions) + 1);
  bad_ = actions_ = 0;
  gain_scale_ = 1.0;
  restart_window();
}

void ProgressMonitor::restart_window() {
  predicted_.setZero();
  sum_p_.setZero();
  sum_d_.setZero();
  spp_ = spd_ = d2_sum_ = error_sum_ = 0.0;
  samples_ = d2_count_ = fresh_seen_ = cycles_ = 0;
}

void ProgressMonitor::pause() {
  restart_window();
  bad_ = 0;
  previous_error_ = -1.0;
}

ProgressAction ProgressMonitor::observe(double t, MatrixCRef A, VectorCRef dx, VectorCRef /*deta*/, VectorCRef eta,
                                        VectorCRef err, bool fresh) {
  if (!s_.enabled) return ProgressAction::None;
  if (fresh) {
    if (fresh_seen_ == 0) eta_start_ = eta;
    predicted_.noalias() += A * dx;                // P_k: the change of η Â predicts since the window began
    for (Eigen::Index i = 0; i < eta.size(); ++i)  // D_k: the change measured; an angle's, the sum of its
      measured_(i) = !(periods_(i) > 0.0) ? eta(i) - eta_start_(i)  // wrapped steps (0 at the window's start)
                     : fresh_seen_ == 0   ? 0.0
                                          : measured_(i) + wrapped_difference(eta(i), eta_prev_(i), periods_(i));
    sum_p_ += predicted_;
    sum_d_ += measured_;
    spp_ += predicted_.squaredNorm();
    spd_ += predicted_.dot(measured_);
    ++samples_;
    scratch_ = err.cwiseQuotient(tol_);
    error_sum_ += scratch_.norm();
    // σ of η from second differences of fresh samples: Var(e_k − 2e_{k−1} + e_{k−2}) = 6σ² for white
    // noise, while a smooth motion adds almost nothing.
    if (fresh_seen_ >= 2) {
      scratch_ = eta - 2.0 * eta_prev_ + eta_prev2_;
      for (Eigen::Index i = 0; i < eta.size(); ++i)
        if (periods_(i) > 0.0)
          scratch_(i) = wrapped_difference(eta(i), eta_prev_(i), periods_(i)) -
                        wrapped_difference(eta_prev_(i), eta_prev2_(i), periods_(i));
      d2_sum_ += scratch_.squaredNorm();
      ++d2_count_;
    }
    eta_prev2_ = eta_prev_;
    eta_prev_ = eta;
    ++fresh_seen_;
  }
  if (++cycles_ < window_cycles_) return ProgressAction::None;
  const bool bad = judge_window();
  restart_window();
  bad_ = bad ? bad_ + 1 : 0;
  if (bad_ < s_.patience) return ProgressAction::None;
  bad_ = 0;
  previous_error_ = -1.0;  // after an action the next window starts the comparison afresh
  ProgressAction a = ProgressAction::Fault;
  if (actions_ < s_.max_actions) {
    ++actions_;
    const bool relearn = can_relearn_;
    const bool lower = !relearn || actions_ >= 2;
    if (lower) gain_scale_ *= s_.gain_factor;
    a = relearn && lower ? ProgressAction::RelearnLowerGain
        : relearn        ? ProgressAction::Relearn
                         : ProgressAction::LowerGain;
  }
  if (events_.size() < events_.capacity())
    events_.push_back(Event{t, a, last_slope_, last_error_start_, last_error_end_});
  return a;
}

void ProgressMonitor::relearn_refused() {
  if (events_.empty() || events_.back().action != ProgressAction::Relearn) return;
  gain_scale_ *= s_.gain_factor;
  events_.back().action = ProgressAction::LowerGain;
}

bool ProgressMonitor::judge_window() {
  if (samples_ < 3 || d2_count_ < 1) return false;
  const double n = samples_;
  const double error = error_sum_ / n;  // the window's mean error, in tolerances: far less noisy than one sample
  const double before = previous_error_;
  previous_error_ = error;
  if (before < 0.0) return false;  // the first window since a start: nothing to compare with
  last_error_start_ = before;
  last_error_end_ = error;
  // Near the target the error is what the noise and the tolerance allow: nothing to judge.
  if (error <= 2.0 * std::sqrt(static_cast<double>(tol_.size()))) return false;
  // The error came down (by more than min_decrease of itself): progress, whatever Â predicted.
  if (error < (1.0 - s_.min_decrease) * before) return false;
  // D_k = β P_k + noise over the window's samples: the least-squares slope β (with an intercept:
  // the window's first η is as noisy as any) is "measured / predicted" along the prediction, and
  // its noise is σ / √S_pp, so the window says something once √S_pp > min_signal · σ.
  const double s_pp = spp_ - sum_p_.squaredNorm() / n;
  const double s_pd = spd_ - sum_p_.dot(sum_d_) / n;
  const double sigma = std::sqrt(d2_sum_ / (6.0 * d2_count_));
  if (!(s_pp > 0.0) || !(std::sqrt(s_pp) > s_.min_signal * sigma)) return false;
  last_slope_ = s_pd / s_pp;
  // Opposite signs (β ≤ 0) are below 1/max_ratio too.
  return !(last_slope_ * s_.max_ratio >= 1.0 && last_slope_ <= s_.max_ratio);
}

std::string ProgressMonitor::fault_message() const {
  std::string done;
  for (const Event& e : events_)
    if (e.action != ProgressAction::Fault)
      done += fmt::format("{}{} at {:.2f} s", done.empty() ? "" : ", ", to_string(e.action), e.t);
  return fmt::format(
      "no progress: the commanded motion does not change η as Â predicts (over {:g} s: measured/predicted {:.3g}, "
      "outside [{:.3g}, {:.3g}]) and the mean error did not come down ({:.3g}, then {:.3g} tolerances), after {} "
      "action{} ({})",
      s_.window, last_slope_, 1.0 / s_.max_ratio, s_.max_ratio, last_error_start_, last_error_end_, actions_,
      actions_ == 1 ? "" : "s", done.empty() ? "none" : done);
}

const char* to_string(ProgressAction a) {
  switch (a) {
    case ProgressAction::None:
      return "none";
    case ProgressAction::Relearn:
      return "relearn";
    case ProgressAction::LowerGain:
      return "lower_gain";
    case ProgressAction::RelearnLowerGain:
      return "relearn+lower_gain";
    case ProgressAction::Fault:
      return "fault";
  }
  return "none";
}

}  // namespace softservo::host
