// The testing-deformation run of `least_squares` under `softservo identify`
// (identifiable.hpp): while it exists, the estimator keeps the loop in its
// exploration phase for the whole run, commanding IdentificationMotion, and
// records every fresh (x, η) pair the loop observes. After the run, data()
// feeds fit_least_squares().
//
// Storage for duration/period + margin samples is allocated up front, so
// recording never allocates in the loop; a longer run stops recording
// (samples() tells how many were kept).
#pragma once

#include "estimators/identification_motion.hpp"
#include "estimators/least_squares_fit.hpp"

#include <softservo/estimator.hpp>

namespace softservo::estimators {

class IdentificationRecorder {
 public:
  // amplitude: m entries; the run lasts duration_s at the given period.
  // m feature values; `amplitude` has one entry per robot coordinate (n).
  IdentificationRecorder(int m, const Vector& amplitude, double frequency_hz, double duration_s, double period);

  // The period of each η coordinate (Context::eta_periods; empty: none is an
  // angle): an angle is recorded unwrapped, continuous across its seam, so
  // the fit sees the motion and not a 2π jump.
  void set_periods(VectorCRef periods) { periods_ = periods; }
  // The start is the first sample (when finite); restarts the motion.
  void start(VectorCRef eta0, VectorCRef x0);
  // [loop] One cycle's observation; non-finite samples are skipped.
  void record(const EstimatorInput& in);
  // [loop] The testing-deformation velocity at the last recorded time.
  void velocity(VectorRef u) const;

  int samples() const { return count_; }
  IdentificationData data() const;  // allocates: after the run

 private:
  IdentificationMotion motion_;
  Matrix xs_, etas_;
  Vector periods_;
  int count_ = 0;
  double t0_ = -1.0, t_ = 0.0;
};

}  // namespace softservo::estimators
