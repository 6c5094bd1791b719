#include "estimators/noise_estimator.hpp"

#include <softservo/angles.hpp>

#include <algorithm>
#include <cmath>

namespace softservo::estimators {

namespace {
constexpr double kMedianOfAbsNormal = 0.6744897501960817;  // median |X|, X ~ N(0, 1)
// variance of the first, second and third difference of white noise, in σ²
constexpr double kDifferenceVariance[3] = {2.0, 6.0, 20.0};
// a sample is noise only when the motion explains less than this share of it
constexpr double kExplainedShare = 0.25;
// ... or when its difference is below this share of its rate (a smooth motion)
constexpr double kSmoothness = 0.1;
// weight of the newest gap in the mean number of cycles per fresh sample
constexpr double kGapWeight = 0.05;
}  // namespace

void NoiseEstimator::configure(int size, int x_size, int window) {
  size_ = size;
  window_ = std::max(window, 3);
  samples_.assign(static_cast<std::size_t>(window_) * static_cast<std::size_t>(size_), 0.0);
  scratch_.assign(static_cast<std::size_t>(window_), 0.0);
  last_eta_ = d_eta_ = explained_ = sigma_ = Vector::Zero(size_);
  last_x_ = d_x_ = Vector::Zero(x_size);
  rate_eta_ = Matrix::Zero(size_, 3);
  rate_x_ = Matrix::Zero(x_size, 3);
  clear();
}

void NoiseEstimator::clear() {
  count_ = head_ = 0;
  fresh_seen_ = rates_ = fresh_count_ = 0;
  cycles_since_fresh_ = 0;
  cycles_per_sample_ = 1.0;
  sigma_.setZero();
}

void NoiseEstimator::feed(VectorCRef eta, VectorCRef deta, VectorCRef x, const Matrix& A) {
  if (!eta.allFinite() || !deta.allFinite() || !x.allFinite()) return;
  ++cycles_since_fresh_;
  const bool fresh = fresh_seen_ == 0 || (deta.array() != 0.0).any();
  if (!fresh) return;
  if (fresh_seen_ > 0) {
    const double gap = cycles_since_fresh_;
    if (rates_ >= 1) cycles_per_sample_ += kGapWeight * (gap - cycles_per_sample_);
    // shift the rate history and add the newest
    rate_eta_.col(2) = rate_eta_.col(1);
    rate_eta_.col(1) = rate_eta_.col(0);
    wrapped_difference(eta, last_eta_, periods_, rate_eta_.col(0));
    rate_eta_.col(0) /= gap;
    rate_x_.col(2) = rate_x_.col(1);
    rate_x_.col(1) = rate_x_.col(0);
    rate_x_.col(0) = (x - last_x_) / gap;
    rates_ = std::min(rates_ + 1, 3);
    // the highest difference the history allows: first, second or third
    const int order = rates_ - 1;
    if (order == 0) {
      d_eta_ = rate_eta_.col(0);
      d_x_ = rate_x_.col(0);
    } else if (order == 1) {
      d_eta_ = rate_eta_.col(0) - rate_eta_.col(1);
      d_x_ = rate_x_.col(0) - rate_x_.col(1);
    } else {
      d_eta_ = rate_eta_.col(0) - 2.0 * rate_eta_.col(1) + rate_eta_.col(2);
      d_x_ = rate_x_.col(0) - 2.0 * rate_x_.col(1) + rate_x_.col(2);
    }
    d_eta_ *= gap;
    d_x_ *= gap;
    explained_.noalias() = A * d_x_;
    // The sample counts when the motion cannot have made it: its share is
    // small, or the motion is smooth (its difference tiny against its rate).
    // What counts is the part the motion does not explain.
    const bool small_share = explained_.norm() <= kExplainedShare * d_eta_.norm();
    const bool smooth = order > 0 && d_x_.norm() <= kSmoothness * gap * rate_x_.col(0).norm();
    d_eta_ -= explained_;
    if ((small_share || smooth) && order == 2) {
      double* row = samples_.data() + static_cast<std::size_t>(head_) * static_cast<std::size_t>(size_);
      for (int i = 0; i < size_; ++i) row[i] = std::fabs(d_eta_(i));
      head_ = (head_ + 1) % window_;
      count_ = std::min(count_ + 1, window_);
      refresh_sigma();
    } else if (count_ == 0) {
      // warm-up: the latest lower-order difference stands in
      if (small_share || smooth)
        sigma_ = d_eta_.cwiseAbs() / std::sqrt(kDifferenceVariance[order]);
      else
        sigma_.setZero();
    }
  }
  cycles_since_fresh_ = 0;
  last_eta_ = eta;
  last_x_ = x;
  fresh_seen_ = 1;
  fresh_count_ = std::min(fresh_count_ + 1, 1 << 30);
}

void NoiseEstimator::refresh_sigma() {
  const auto n = static_cast<std::size_t>(count_);
  const double to_sigma = 1.0 / (kMedianOfAbsNormal * std::sqrt(kDifferenceVariance[2]));
  for (int i = 0; i < size_; ++i) {
    for (std::size_t k = 0; k < n; ++k)
      scratch_[k] = samples_[k * static_cast<std::size_t>(size_) + static_cast<std::size_t>(i)];
    auto mid = scratch_.begin() + static_cast<std::ptrdiff_t>(n / 2);
    std::nth_element(scratch_.begin(), mid, scratch_.begin() + static_cast<std::ptrdiff_t>(n));
    sigma_(i) = *mid * to_sigma;
  }
}

double NoiseEstimator::filtered_noise_gain(double alpha) const {
  const double n = std::max(cycles_per_sample_, 1.0);
  return alpha * std::sqrt(2.0 / (1.0 + std::pow(1.0 - alpha, n)));
}

double NoiseEstimator::level_noise_gain(double alpha) const {
  const double beta = std::pow(1.0 - alpha, std::max(cycles_per_sample_, 1.0));
  return std::sqrt(2.0 * (1.0 - beta) / (1.0 + beta));
}

}  // namespace softservo::estimators
