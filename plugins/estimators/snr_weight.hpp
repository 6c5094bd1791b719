// The weight of one secant pair by its signal-to-noise ratio, shared by the
// online estimators (broyden, rls, sliding_window; online_estimator.hpp).
//
// A hard dead zone applies a pair in full when its excitation clears
// `dead_zone` × ν and not at all below: at 2 px of noise, a slow control
// motion almost never clears it, and Â stays what the noisy test motions
// gave — wrong-signed or near-singular, for the whole run. The weight keeps
// the dead zone's decision above it (w = 1) and replaces "nothing" below it
// by a step in proportion to the evidence:
//
//   S = ‖Â Σδx_f‖                 the change the motion should have made
//   w = min(1, (S / (dead_zone · ν))²)
//
// S is the prediction, not the measured ‖Σδη_f‖: that one carries the noise
// itself, and a pair of pure noise (the robot creeping, one cycle's δη
// mostly noise) would earn a weight of its own — tried: with the measured
// change less ν², one-cycle pairs at 1 px took Broyden's Â from 20 % to
// 67 % off in 30 s. w ∝ S² makes the noise a weak pair carries into Â
// (∝ w · ν/‖δx‖) fall faster than its signal (∝ w · S/‖δx‖), as a Kalman
// gain P/(P + R) does for R ≫ P. Without noise (ν = 0) w = 1 exactly, so a
// noise-free run is the rule's own, bit for bit.
#pragma once

#include <algorithm>
#include <cmath>

namespace softservo::estimators {

// [loop] predicted = ‖Â Σδx_f‖, noise = ν (η units) of the same pair,
// dead_zone the threshold in units of ν (≤ 0: no dead zone).
inline double snr_weight(double predicted, double noise, double dead_zone) {
  if (!(noise > 0.0) || !(dead_zone > 0.0)) return 1.0;
  const double threshold = dead_zone * noise;
  const double w = (predicted * predicted) / (threshold * threshold);
  return std::isfinite(w) ? std::clamp(w, 0.0, 1.0) : 0.0;
}

}  // namespace softservo::estimators
