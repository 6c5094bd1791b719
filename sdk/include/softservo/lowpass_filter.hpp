// softservo/lowpass_filter.hpp — the first-order low-pass filter, on a
// vector of channels, that every component and the host share (API minor 7).
//
// Each channel runs once per sample period δt:
//
//     y_k = y_{k-1} + α (x_k − y_{k-1}),   α = 1 − exp(−2π f_c δt),
//
// the exact discretisation of 1/(1 + s/(2π f_c)) for a sample-and-hold
// input, stable for any cut-off f_c (Hz). f_c <= 0 disables it: α = 1,
// y = x. A channel's first sample after a restart initialises it (no
// start-up ramp from 0). Its lag for a slowly varying input (the group
// delay at DC, exact for a ramp once the start-up transient has died) is
// (1 − α)/α periods.
//
// The arithmetic is compiled once, in the SDK library, so every user gets
// the same numbers bit for bit whatever its own compiler flags.
//
//   LowPassFilter f;
//   f.configure(m, 10.0, ctx.period);    // construct / reset: allocates
//   const Vector& y = f.filter(deta);    // [loop]
#pragma once

#include "softservo/types.hpp"

#include <cstdint>
#include <vector>

namespace softservo {

class LowPassFilter {
 public:
  // α of a cut-off f_c (Hz) at sample period dt (s): 1 − exp(−2π f_c dt);
  // 1 (no filtering) for f_c <= 0.
  static double alpha_for(double cutoff_hz, double dt);

  // `size` channels, every one restarted. Allocates: not for the loop.
  void configure(int size, double cutoff_hz, double dt);

  // Every channel restarted: the next sample of each initialises it.
  void clear();
  // [loop] Channel i restarted (e.g. a tracked point that was lost).
  void restart(Eigen::Index i) { primed_[static_cast<std::size_t>(i)] = 0; }

  // [loop] Feeds one sample of every channel (x.size() == size()); returns
  // the filtered values.
  const Vector& filter(VectorCRef x);
  // [loop] Feeds one sample of channel i only; returns its filtered value.
  double filter(Eigen::Index i, double x);

  const Vector& value() const { return y_; }
  Eigen::Index size() const { return y_.size(); }
  double alpha() const { return alpha_; }
  // The cut-off, Hz, and the sample period, s, it was configured with.
  double cutoff() const { return cutoff_; }
  double period() const { return period_; }
  // Lag for slowly varying input, in periods: (1 − α)/α.
  double lag_periods() const { return (1.0 - alpha_) / alpha_; }
  // Frequency (Hz) at which the discrete filter's gain is 1/√2 (Nyquist
  // when it never drops that far).
  double cutoff_3db() const;

 private:
  Vector y_;
  std::vector<std::uint8_t> primed_;  // per channel: y_ holds a filtered value
  double alpha_ = 1.0;
  double cutoff_ = 0.0;
  double period_ = 0.0;
};

}  // namespace softservo
