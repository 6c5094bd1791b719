// point_filter.hpp — optional low-pass filter on the tracked points s
// (the paper filters its observations before the Broyden update).
//
// Each coordinate of each valid point goes through the SDK's first-order
// low-pass (softservo/lowpass_filter.hpp, the one the estimators use too),
// run once per control period δt:
//
//     y_k = y_{k-1} + α (s_k − y_{k-1}),   α = 1 − exp(−2π f_c δt).
//
// f_c is the cut-off (Hz) of the continuous first-order filter it
// discretises. Its lag for slowly varying s (group delay at DC, exact for a
// ramp once the start-up transient has died) is (1 − α)/α periods, i.e.
// 1/(exp(2π f_c δt) − 1) periods.
//
// Default cut-off: f_c = ln 2 / (2π δt) — α = 1/2, exactly one period of lag
// whatever δt is: 27.6 Hz at the paper's δt = 4 ms (the discrete filter's
// own −3 dB frequency is then arccos(3/4)/(2π δt) = 28.8 Hz; cutoff_3db()).
// A higher cut-off lags less; a lower one smooths more and lags more than
// one period (the caller chose it).
//
// Validity: an invalid point is not fed to the filter and its output is
// marked invalid too; when it becomes valid again the filter restarts from
// that measurement (no blending with a position from before the loss).
#pragma once

#include "softservo/lowpass_filter.hpp"
#include "softservo/types.hpp"

namespace softservo::host {

class PointFilter {
 public:
  // period: δt (s, > 0). cutoff_hz <= 0 selects the default above.
  explicit PointFilter(double period, double cutoff_hz = 0.0);

  static double default_cutoff(double period);

  double period() const { return period_; }
  double cutoff() const { return cutoff_; }
  double alpha() const { return LowPassFilter::alpha_for(cutoff_, period_); }
  // Lag for slowly varying input, in periods and in seconds.
  double lag_periods() const { return (1.0 - alpha()) / alpha(); }
  double lag_seconds() const { return lag_periods() * period_; }
  // Frequency (Hz) where the discrete filter's gain is 1/√2.
  double cutoff_3db() const { return filter_.cutoff_3db(); }

  // Forgets everything; the next apply() of a valid point starts from it.
  // Sizes the state for k points (may allocate: not in the loop).
  void reset(int k);

  // [loop] Filters s in place. s.size() must equal the k of reset() (a
  // different size resets first, which allocates).
  void apply(PointSet& s);

 private:
  double period_, cutoff_;
  LowPassFilter filter_;  // 2k channels: u and v of each point
};

}  // namespace softservo::host
