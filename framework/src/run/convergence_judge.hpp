// When a run has converged, judged above the measurement noise
// (docs/user-guide.md §1, "Converged").
//
// The judge keeps the error Δη of the last W control cycles, W = settle/δt.
// The run has converged when, over that window,
//   (a) the mean of every coordinate is inside its tolerance: |mean Δη_i| < tol_i, and
//   (b) no sample strays further than the noise explains: |Δη_i| < tol_i + 4 σ_i,
// where σ_i is the measurement noise of coordinate i, estimated from the
// second differences of the window's fresh samples (a new measurement, not a
// held one): for white noise Var(e_k − 2e_{k−1} + e_{k−2}) = 6σ², while a
// smooth approach to the target contributes almost nothing, so σ measures the
// noise and not the motion.
//
// Without noise σ ≈ 0 and the rule is the classic one: every |Δη_i| below
// tol_i for `settle` seconds. With noise the classic rule asks every sample
// of a random sequence to stay in a band that may be narrower than the noise
// (at 0.5 px of noise and 1 px of tolerance, 0.5 s of 4 ms cycles pass with
// probability ~1e-5, whatever the controller); the window mean is ~√N times
// less noisy, and (b) still refuses a trajectory that merely passes through
// the band.
#pragma once

#include "softservo/types.hpp"

#include <vector>

namespace softservo::host {

class ConvergenceJudge {
 public:
  // Allocates the window; `tolerance` has one entry per η coordinate.
  ConvergenceJudge(const Vector& tolerance, double settle, double dt);

  // [loop] One control-phase cycle at time t. `fresh` when err comes from a
  // new measurement. Returns true when the window satisfies (a) and (b).
  bool add(double t, VectorCRef err, bool fresh);
  // [loop] A cycle outside the control phase (exploring, holding): the window
  // starts again.
  void restart();

  // The time of the window's first cycle: when Δη entered the band for good.
  double window_start() const { return t_start_; }
  // σ per coordinate: measured over the current window when it is full,
  // else the last one measured; false until a full window held at least
  // three fresh samples.
  bool noise_known() const;
  const Vector& noise() const;
  // Seconds of loop time the window spans.
  double window_s() const { return static_cast<double>(w_) * dt_; }

 private:
  int slot(int k) const { return (head_ + k) % w_; }  // k-th oldest sample of a full window
  void measure_noise() const;                         // noise_ from the second differences inside the window
  bool judge_exactly();

  Vector tol_;
  double dt_;
  int w_;
  Matrix samples_;                    // m × W ring of Δη
  std::vector<unsigned char> fresh_;  // per slot: a new measurement, not a held one
  std::vector<double> t_;             // per slot: its loop time
  int head_ = 0, count_ = 0;
  Vector sum_;  // running sum over the window (a cheap first test of the mean)
  Vector mean_;
  // Measured on demand; `measured_at_` is the add() count it is valid for.
  mutable Vector noise_, d2_, prev_, last_;
  mutable bool noise_known_ = false;
  mutable long measured_at_ = -1;
  long added_ = 0;
  double t_start_ = 0.0;
};

}  // namespace softservo::host
