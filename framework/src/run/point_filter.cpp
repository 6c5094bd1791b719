#include "run/point_filter.hpp"

#include "softservo/error.hpp"

#include <cmath>
#include <numbers>

namespace softservo::run {

double PointFilter::default_cutoff(double period) { return std::log(2.0) / (2.0 * std::numbers::pi * period); }

PointFilter::PointFilter(double period, double cutoff_hz) : period_(period) {
  if (!(period > 0)) throw ConfigError("period", "point filter: the period must be > 0");
  cutoff_ = cutoff_hz > 0 ? cutoff_hz : default_cutoff(period);
  alpha_ = 1.0 - std::exp(-2.0 * std::numbers::pi * cutoff_ * period);
}

double PointFilter::cutoff_3db() const {
  // |H(e^{jw})|² = α² / (1 − 2(1−α)cos w + (1−α)²) = 1/2  →  cos w.
  const double b = 1.0 - alpha_;
  const double c = (1.0 + b * b - 2.0 * alpha_ * alpha_) / (2.0 * b);
  if (b <= 0 || c <= -1.0) return 0.5 / period_;  // never drops to -3 dB below Nyquist
  return std::acos(std::min(1.0, c)) / (2.0 * std::numbers::pi * period_);
}

void PointFilter::reset(int k) {
  state_.setZero(2 * k);
  primed_.assign(static_cast<std::size_t>(k), 0);
}

void PointFilter::apply(PointSet& s) {
  if (s.size() != static_cast<int>(primed_.size())) reset(s.size());
  for (int i = 0; i < s.size(); ++i) {
    if (!s.valid[i]) {
      primed_[i] = 0;
      continue;
    }
    for (int c = 2 * i; c < 2 * i + 2; ++c) {
      if (primed_[i])
        state_[c] += alpha_ * (s.uv[c] - state_[c]);
      else
        state_[c] = s.uv[c];
      s.uv[c] = state_[c];
    }
    primed_[i] = 1;
  }
}

}  // namespace softservo::run
