// Measures the noise of the feature vector η online, per coordinate, so an
// estimator can tell an informative observation from one that is only noise.
//
// Why second differences of fresh samples: a smooth motion has a second
// difference near zero, white measurement noise of standard deviation σ has
// one of variance 6σ² (η_k − 2η_{k−1} + η_{k−2}). Only fresh samples count
// (a cycle whose δη is exactly zero reuses the last camera frame: a 30 fps
// camera under a 250 Hz loop), so the staircase of a held frame is not
// mistaken for motion. The statistic is the median of |δ²η_i| over the last
// `window` fresh samples, σ̂_i = median / (0.6745 √6): the median ignores the
// few large second differences of a reversal (a test motion turning round)
// that a mean of squares would count as noise.
//
// The estimator also measures how many loop cycles pass between fresh
// samples, which the low-pass filter's noise gain depends on
// (filtered_noise_gain()).
#pragma once

#include <softservo/types.hpp>

#include <vector>

namespace softservo::estimators {

class NoiseEstimator {
 public:
  // May allocate: the ring buffer of `window` samples per coordinate.
  void configure(int size, int window);
  void clear();

  // [loop] Feeds one cycle's η and raw δη (no allocation).
  void feed(VectorCRef eta, VectorCRef deta);

  // σ̂ per coordinate, η units (zero until two second differences were seen).
  const Vector& sigma() const { return sigma_; }
  // Mean number of loop cycles per fresh sample (1 when every cycle is fresh).
  double cycles_per_sample() const { return cycles_per_sample_; }

  // Standard deviation of the noise that reaches a first-order low-pass
  // y += α (δη − y) of the raw differences δη, per unit σ: for noise that is
  // fresh every N cycles, right after a fresh sample,
  //   var(y) = 2 α² σ² / (1 + (1 − α)^N)
  // (N = 1: 2α²/(2 − α); α = 1, no filter: 2, the variance of n_k − n_{k−1}).
  double filtered_noise_gain(double alpha) const;

 private:
  void refresh_sigma();

  int size_ = 0, window_ = 0;
  std::vector<double> abs_d2_;    // window_ × size_, ring buffer of |δ²η_i|
  std::vector<double> scratch_;   // window_, for the median
  int count_ = 0, head_ = 0;
  Vector last_fresh_, last_delta_;
  int fresh_seen_ = 0;
  int cycles_since_fresh_ = 0;
  double cycles_per_sample_ = 1.0;
  Vector sigma_;
};

}  // namespace softservo::estimators
