#include "run/dither.hpp"

#include "softservo/angles.hpp"

#include <algorithm>
#include <cmath>

namespace softservo::host {

namespace {
// The median of |N(0, 6σ²)|, a second difference of white noise: 0.6745·√6 σ.
const double kMedianOfSecondDifference = 0.6745 * std::sqrt(6.0);
}  // namespace

void Dither::configure(const ProgressSettings& s, const Vector& tolerance, const Vector& periods, double dt, int n) {
  amplitude_ = s.enabled ? s.dither : 0.0;
  frequency_ = s.dither_frequency;
  noise_gate_ = s.dither_noise;
  stall_ = s.dither_stall;
  window_cycles_ = std::max(1, static_cast<int>(std::lround(s.window / dt)));
  ramp_rate_ = 1.0 / s.window;
  dt_ = dt;
  tol_ = tolerance;
  periods_ = periods;
  peak_ = envelope_ = law_speed_ = d_ = Vector::Zero(n);
  eta_prev_ = step_prev_ = step_ = Vector::Zero(tolerance.size());
  ring_.fill(0.0);
  fresh_ = 0;
  noise_ = last_ = 0.0;
  pause();
}

void Dither::explored(VectorCRef u) { peak_ = peak_.cwiseMax(u.cwiseAbs()); }

void Dither::observe(VectorCRef eta) {
  if (fresh_ >= 1) wrapped_difference(eta, eta_prev_, periods_, step_);  // an angle the short way round
  if (fresh_ >= 2) {
    ring_[static_cast<std::size_t>(fresh_ % kSamples)] = (step_ - step_prev_).cwiseQuotient(tol_).norm();
    if (fresh_ >= kSamples + 1) {
      sorted_ = ring_;
      auto mid = sorted_.begin() + kSamples / 2;
      std::nth_element(sorted_.begin(), mid, sorted_.end());
      noise_ = *mid / kMedianOfSecondDifference;
    }
  }
  step_prev_ = step_;
  eta_prev_ = eta;
  ++fresh_;
}

void Dither::apply(double t, VectorCRef err, VectorRef u) {
  last_ = 0.0;
  if (!(amplitude_ > 0.0) || !(frequency_ > 0.0)) return;
  const double ramp = std::min(1.0, ramp_rate_ * dt_);  // a full ramp per window
  const double beta = 1.0 - std::exp(-frequency_ * dt_);
  const double distance = err.cwiseQuotient(tol_).norm();  // in tolerances
  const double near = std::clamp(0.5 * (distance - 2.0), 0.0, 1.0);
  error_sum_ += distance;
  if (++cycles_ >= window_cycles_) {
    const double error = error_sum_ / cycles_;
    stalled_ = previous_error_ > 0.0 && error > (1.0 - stall_) * previous_error_;
    previous_error_ = error;
    error_sum_ = 0.0;
    cycles_ = 0;
  }
  const bool noisy = noise_ > noise_gate_ && stalled_;
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    law_speed_(i) += beta * (std::abs(u(i)) - law_speed_(i));
    const double a = amplitude_ * peak_(i);
    const double target = noisy && a > 0.0 ? near * std::clamp(1.0 - law_speed_(i) / a, 0.0, 1.0) : 0.0;
    envelope_(i) += std::clamp(target - envelope_(i), -ramp, ramp);
    d_(i) = envelope_(i) * a * std::sin(2.0 * M_PI * frequency_ * (1.0 + 0.5 * static_cast<double>(i)) * t);
  }
  if (envelope_.maxCoeff() > 0.0) {
    u += d_;
    last_ = d_.norm();
  }
}

void Dither::pause() {
  envelope_.setZero();
  law_speed_.setZero();
  last_ = 0.0;
  error_sum_ = 0.0;
  previous_error_ = -1.0;
  cycles_ = 0;
  stalled_ = false;
}

}  // namespace softservo::host
