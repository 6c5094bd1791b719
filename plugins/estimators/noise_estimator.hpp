// Measures the noise of the feature vector η online, per coordinate, so an
// estimator can tell an informative observation from one that is only noise.
//
// The statistic: third differences of η's rate between fresh samples. A cycle
// whose δη is exactly zero reuses the last camera frame (a 30 fps camera
// under a 250 Hz loop), so only fresh samples count, and each difference is
// divided by the cycles it spans (ρ_j = (η_j − η_{j−1}) / gap_j), so the
// staircase of held frames with gaps of 8 and 9 cycles is not mistaken for
// noise. For white measurement noise of standard deviation σ the third
// difference ρ_j − 2ρ_{j−1} + ρ_{j−2} times the gap has variance 20σ²
// (coefficients 1, −3, 3, −1); for a smooth motion it is tiny, (ω δt)² of the
// rate. σ̂_i is the median of |that| over the last `window` samples divided
// by 0.6745 √20: the median ignores the few large values of a reversal (a
// test motion turning round) that a mean of squares would count as noise.
//
// A sample counts only when the robot's motion cannot have made it — its
// share Â d_x (d_x: x's same difference) is below a quarter of η's d_η, or
// the motion is smooth (‖d_x‖ below a tenth of x's rate times the gap) — and
// what counts is the unexplained part d_η − Â d_x. So a linear plant driven
// noise-free gives σ̂ ≈ 0 (exactly 0 for a white-noise motion, which a jerky
// test input is), a robot at rest under pixel noise gives the pixel noise,
// and a smooth motion keeps refreshing the window, so an old disturbance (η
// jumping when the object is knocked) does not stay in it.
//
// Until the first third difference counts, the latest lower-order difference
// stands in (the first, variance 2σ², then the second, 6σ²), so the first
// cycles are guarded too. The first difference is the motion itself when Â(0)
// is far smaller than the plant (an identity Â(0) in px/m), so a noise-free
// run can lose its very first update to the dead zone; the second difference
// of a smooth motion then clears it.
#pragma once

#include <softservo/types.hpp>

#include <vector>

namespace softservo::estimators {

class NoiseEstimator {
 public:
  // May allocate: the ring buffer of `window` samples per coordinate.
  // size: η's m entries; x_size: x's n; window: samples kept.
  void configure(int size, int x_size, int window);
  void configure(int size, int window) { configure(size, size, window); }
  void clear();
  // The period of each η coordinate (Context::eta_periods; empty: none is
  // an angle): successive η are differenced the short way round a seam.
  void set_periods(VectorCRef periods) { periods_ = periods; }

  // [loop] Feeds one cycle's η, raw δη, x and the current estimate Â (no
  // allocation).
  void feed(VectorCRef eta, VectorCRef deta, VectorCRef x, const Matrix& A);

  // σ̂ per coordinate, η units (zero until a fresh difference was seen).
  const Vector& sigma() const { return sigma_; }
  // True once a difference of two fresh samples was seen, so sigma() is a
  // measurement (possibly zero: no noise) rather than "not known yet".
  bool measured() const { return rates_ > 0; }
  // Fresh samples seen since clear(): how much σ̂ rests on (one difference
  // of two samples can be small by chance; eight rarely are all).
  int fresh_samples() const { return fresh_count_; }
  // Mean number of loop cycles per fresh sample (1 when every cycle is fresh).
  double cycles_per_sample() const { return cycles_per_sample_; }

  // Standard deviation of the noise that reaches a first-order low-pass
  // y += α (δη − y) of the raw differences δη, per unit σ: for noise that is
  // fresh every N cycles, right after a fresh sample,
  //   var(y) = 2 α² σ² / (1 + (1 − α)^N)
  // (N = 1: 2α²/(2 − α); α = 1, no filter: 2, the variance of n_k − n_{k−1}).
  double filtered_noise_gain(double alpha) const;
  // Standard deviation, per unit σ, of a sum of consecutive filtered
  // differences Σ y — the difference of two filtered levels of η — at its
  // largest (levels far apart, independent): √2 times the filtered level's,
  //   var(level) = σ² (1 − β) / (1 + β),  β = (1 − α)^N
  // (N = 1: α/(2 − α); α = 1: 1, the raw sample).
  double level_noise_gain(double alpha) const;

 private:
  void refresh_sigma();

  int size_ = 0, window_ = 0;
  std::vector<double> samples_;  // window_ × size_, ring buffer of |third difference| · gap
  std::vector<double> scratch_;  // window_, for the median
  int count_ = 0, head_ = 0;
  Vector last_eta_, last_x_;
  Vector periods_;
  Matrix rate_eta_, rate_x_;  // m × 3 and n × 3: the last three rates, newest first
  Vector d_eta_, d_x_, explained_;
  int fresh_seen_ = 0, rates_ = 0, fresh_count_ = 0;
  int cycles_since_fresh_ = 0;
  double cycles_per_sample_ = 1.0;
  Vector sigma_;
};

}  // namespace softservo::estimators
