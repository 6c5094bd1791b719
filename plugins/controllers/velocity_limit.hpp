// The velocity limit every law honours: when any |u_i| exceeds its limit
// u_max,i, the whole of u is scaled by κ = min_i u_max,i/|u_i| < 1, so the
// commanded direction is kept (clipping coordinates one by one would turn it),
// and every |u_i| <= u_max,i then holds exactly — the product can round one
// ulp above the limit, which is clamped away (softservo::scale_into_limits).
#pragma once

#include <softservo/types.hpp>

namespace softservo::controllers {

class VelocityLimit {
 public:
  VelocityLimit() = default;
  // `limits` has m entries; 0 means "no limit" for that coordinate.
  explicit VelocityLimit(Vector limits);

  // [loop] Scales u in place; returns κ ∈ (0, 1] (1 = untouched).
  double apply(VectorRef u) const;
  const Vector& limits() const { return limits_; }

 private:
  Vector limits_;     // as configured (0 = none)
  Vector effective_;  // the same with +inf for "none"
};

}  // namespace softservo::controllers
