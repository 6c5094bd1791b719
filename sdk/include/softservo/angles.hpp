// softservo/angles.hpp — feature values that live on a circle, and the
// difference of two of them. Since the API minor of version.hpp's list that
// names "angle coordinates".
//
// A signed angle θ = atan2(...) jumps from +π to −π where it crosses the
// seam, although the object barely moved. η − η* taken plainly is then about
// 2π too large (−6.01 rad instead of +0.27), and a law chases the long way
// round. A feature whose coordinates are angles declares them, with the
// period after which a value means the same again:
//
//   class MyAngle final : public softservo::Feature, public softservo::AngleCoordinates {
//     double period(int i) const noexcept override { return i == 0 ? 2 * M_PI : 0.0; }
//   };
//
//   * 2π for a direction (atan2): values in (−π, π];
//   * π for an axis, which has no arrow (an ellipse's orientation): values
//     in a window (c − π/2, c + π/2] of the feature's choosing;
//   * 0 for an ordinary value (pixels, lengths, curvature, or an unsigned
//     angle such as arccos's [0, π], which has no seam to wrap).
//
// What the host does (it finds the interface by dynamic_cast after building
// the feature; the type information lives in the SDK library): every
// difference of two η values it takes — the error Δη = η − η*, the step δη
// an estimator gets, the convergence judge's window, log.csv's err columns —
// is wrapped_difference(), so it lies in (−P/2, P/2] for a coordinate of
// period P. Estimators, controllers and observers learn the periods of all
// m coordinates from Context::eta_periods, for the differences of η they take
// themselves (test motions' η(+) − η(−), a noise estimate from successive η).
// A feature that does not implement the interface (every feature built
// before this minor) declares no angles: its differences are plain, as
// before. Conformance checks a declared coordinate stays inside one period.
#pragma once

#include "softservo/types.hpp"

#include <cmath>

namespace softservo {

class AngleCoordinates {
 public:
  virtual ~AngleCoordinates();

  // The period of coordinate i of this feature's block (0 ≤ i < dimension()):
  // 2π for an angle, π for an axis orientation, 0 for an ordinary value.
  // Asked once after construction; constant for the feature's life.
  virtual double period(int i) const noexcept = 0;
};

// [loop] a − b for a coordinate of period P, wrapped into (−P/2, P/2]; the
// plain a − b when P is 0 (or not positive). Exact for a − b already inside
// the interval, so a feature without angles sees no rounding change.
inline double wrapped_difference(double a, double b, double period) noexcept {
  const double d = a - b;
  if (!(period > 0.0)) return d;
  const double half = 0.5 * period;
  if (d > -half && d <= half) return d;
  double w = std::remainder(d, period);  // in [−P/2, P/2]
  if (w <= -half) w += period;
  return w;
}

// [loop] out = a − b coordinate by coordinate, each wrapped by its period
// (periods has a's size; an empty periods means none is an angle). out may
// alias a or b.
inline void wrapped_difference(VectorCRef a, VectorCRef b, VectorCRef periods, VectorRef out) noexcept {
  if (periods.size() != a.size()) {
    out = a - b;
    return;
  }
  for (Eigen::Index i = 0; i < a.size(); ++i) out(i) = wrapped_difference(a(i), b(i), periods(i));
}

}  // namespace softservo
