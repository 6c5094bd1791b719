// The first-order low-pass filter's arithmetic, compiled once for every user.
#include "softservo/lowpass_filter.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace softservo {

double LowPassFilter::alpha_for(double cutoff_hz, double dt) {
  return cutoff_hz > 0.0 ? 1.0 - std::exp(-2.0 * std::numbers::pi * cutoff_hz * dt) : 1.0;
}

void LowPassFilter::configure(int size, double cutoff_hz, double dt) {
  y_ = Vector::Zero(size);
  primed_.assign(static_cast<std::size_t>(size), 0);
  alpha_ = alpha_for(cutoff_hz, dt);
  cutoff_ = cutoff_hz;
  period_ = dt;
}

void LowPassFilter::clear() {
  y_.setZero();
  std::fill(primed_.begin(), primed_.end(), std::uint8_t{0});
}

double LowPassFilter::filter(Eigen::Index i, double x) {
  auto& primed = primed_[static_cast<std::size_t>(i)];
  if (primed)
    y_[i] += alpha_ * (x - y_[i]);
  else
    y_[i] = x;
  primed = 1;
  return y_[i];
}

const Vector& LowPassFilter::filter(VectorCRef x) {
  for (Eigen::Index i = 0; i < y_.size(); ++i) filter(i, x[i]);
  return y_;
}

double LowPassFilter::cutoff_3db() const {
  // |H(e^{jw})|² = α² / (1 − 2(1−α)cos w + (1−α)²) = 1/2  →  cos w.
  const double b = 1.0 - alpha_;
  const double c = (1.0 + b * b - 2.0 * alpha_ * alpha_) / (2.0 * b);
  if (b <= 0 || c <= -1.0) return 0.5 / period_;  // never drops to -3 dB below Nyquist
  return std::acos(std::min(1.0, c)) / (2.0 * std::numbers::pi * period_);
}

}  // namespace softservo
