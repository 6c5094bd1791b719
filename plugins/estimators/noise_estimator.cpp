#include "estimators/noise_estimator.hpp"

#include <algorithm>
#include <cmath>

namespace softservo::estimators {

namespace {
// median |X| of X ~ N(0, 6σ²) is 0.6745 √6 σ
constexpr double kMedianToSigma = 1.0 / (0.6744897501960817 * 2.449489742783178);
// weight of the newest gap in the mean number of cycles per fresh sample
constexpr double kGapWeight = 0.05;
}  // namespace

void NoiseEstimator::configure(int size, int window) {
  size_ = size;
  window_ = std::max(window, 3);
  abs_d2_.assign(static_cast<std::size_t>(window_) * static_cast<std::size_t>(size_), 0.0);
  scratch_.assign(static_cast<std::size_t>(window_), 0.0);
  last_fresh_ = Vector::Zero(size_);
  last_delta_ = Vector::Zero(size_);
  sigma_ = Vector::Zero(size_);
  clear();
}

void NoiseEstimator::clear() {
  count_ = 0;
  head_ = 0;
  fresh_seen_ = 0;
  cycles_since_fresh_ = 0;
  cycles_per_sample_ = 1.0;
  sigma_.setZero();
}

void NoiseEstimator::feed(VectorCRef eta, VectorCRef deta) {
  if (!eta.allFinite() || !deta.allFinite()) return;
  ++cycles_since_fresh_;
  const bool fresh = fresh_seen_ == 0 || (deta.array() != 0.0).any();
  if (!fresh) return;
  if (fresh_seen_ >= 2)  // a gap between two fresh samples is known
    cycles_per_sample_ += kGapWeight * (cycles_since_fresh_ - cycles_per_sample_);
  cycles_since_fresh_ = 0;
  if (fresh_seen_ >= 2) {
    double* row = abs_d2_.data() + static_cast<std::size_t>(head_) * static_cast<std::size_t>(size_);
    for (int i = 0; i < size_; ++i) row[i] = std::fabs((eta(i) - last_fresh_(i)) - last_delta_(i));
    head_ = (head_ + 1) % window_;
    count_ = std::min(count_ + 1, window_);
    refresh_sigma();
  }
  if (fresh_seen_ >= 1) last_delta_ = eta - last_fresh_;
  last_fresh_ = eta;
  fresh_seen_ = std::min(fresh_seen_ + 1, 2);
}

void NoiseEstimator::refresh_sigma() {
  if (count_ < 2) return;
  const auto n = static_cast<std::size_t>(count_);
  for (int i = 0; i < size_; ++i) {
    for (std::size_t k = 0; k < n; ++k) scratch_[k] = abs_d2_[k * static_cast<std::size_t>(size_) + static_cast<std::size_t>(i)];
    auto mid = scratch_.begin() + static_cast<std::ptrdiff_t>(n / 2);
    std::nth_element(scratch_.begin(), mid, scratch_.begin() + static_cast<std::ptrdiff_t>(n));
    sigma_(i) = *mid * kMedianToSigma;
  }
}

double NoiseEstimator::filtered_noise_gain(double alpha) const {
  const double n = std::max(cycles_per_sample_, 1.0);
  return alpha * std::sqrt(2.0 / (1.0 + std::pow(1.0 - alpha, n)));
}

}  // namespace softservo::estimators
