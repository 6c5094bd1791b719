// Feature `polygon_area`: the signed area of the polygon through the n ≥ 3
// selected points (shoelace formula), one value in px², with its analytic
// Jacobian. Useful to control how much a sheet is stretched or folded, with
// a single coordinate whatever the number of markers.
//
//   A = ½ Σ_i (u_i v_{i+1} − u_{i+1} v_i)            (indices mod n)
//   ∂A/∂u_i = ½ (v_{i+1} − v_{i−1}),   ∂A/∂v_i = ½ (u_{i−1} − u_{i+1})
//
// Image v points down, so a polygon listed counter-clockwise on screen has
// a negative shoelace sum; `orientation` picks which order counts positive.
// A polygon whose area is tiny against its perimeter² (collinear or
// coincident points) has no meaningful orientation: eval() still returns
// the (finite) area and gradient, and flags it Degenerate.
#pragma once

#include <softservo/feature.hpp>

namespace polygon_area {

class PolygonArea final : public softservo::Feature {
 public:
  explicit PolygonArea(const softservo::Context& ctx);
  static std::vector<softservo::ParamSpec> params();

  int dimension() const override { return 1; }
  std::string unit() const override { return "px²"; }
  softservo::FeatureStatus eval(softservo::VectorCRef s, softservo::VectorRef eta,
                                softservo::MatrixRef jac) const override;

 private:
  int n_;
  double sign_;        // +1: counter-clockwise on screen is positive
  double flat_ratio_;  // |A| / perimeter² below this is degenerate
};

}  // namespace polygon_area
