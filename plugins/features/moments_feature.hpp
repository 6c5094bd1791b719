// Feature `moments` — area, centroid and orientation of the polygon through
// N ordered outline points, by Green's theorem.
//
// With the edge cross products (image coordinates, v down; the sign makes an
// outline that is counter-clockwise on screen positive)
//   w_j = u_{j+1} v_j − u_j v_{j+1},   j = 0 … N−1, index N = 0 (closed),
// Green's theorem turns the area integrals into sums over the edges:
//   A     = ½ Σ w_j                                          (px²)
//   c_u   = Σ (u_j + u_{j+1}) w_j / (6A),  c_v likewise        (px)
//   ∫u²   = Σ (u_j² + u_j u_{j+1} + u_{j+1}²) w_j / 12,  ∫v² likewise
//   ∫uv   = Σ (u_j v_{j+1} + 2u_j v_j + 2u_{j+1} v_{j+1} + u_{j+1} v_j) w_j / 24
// and the central second moments μ_uu = ∫u²/A − c_u², μ_vv, μ_uv = ∫uv/A − c_u c_v
// give the orientation of the major axis,
//   θ = ½ atan2(2μ_uv, μ_uu − μ_vv),
// measured from +u towards +v (clockwise on screen, as `angle`'s atan2
// variant). θ is defined modulo π; it is returned in (θ₀ − π/2, θ₀ + π/2],
// θ₀ = `axis_deg`, so choose θ₀ near the object's expected axis: θ only
// wraps half a turn away from it. The orientation row declares period π
// (softservo/angles.hpp), so the host takes θ − θ* the short way round
// across that seam.
//
// `components` picks the rows, in this order: "area" (1), "centroid" (2),
// "orientation" (1). ∂η/∂s is analytic, by the chain rule through the sums
// (each vertex enters its two edges); it is computed about the first point
// (the formulas are translation-consistent, so the shift is only numerics:
// no cancellation of large pixel coordinates).
//
// Degenerate (flagged): |A| ≤ `min_area` (collinear or coincident points, a
// collapsed outline): area A, the centroid falls back to the mean of the
// points (and its Jacobian), θ = θ₀ with zero derivative; the outline
// isotropic (|(μ_uu − μ_vv, 2μ_uv)| ≤ `min_anisotropy` (μ_uu + μ_vv): a
// circle or a regular polygon has no major axis): θ = θ₀, zero derivative.
// A clockwise outline has A < 0; the centroid and θ are the same for either
// orientation.
#pragma once

#include <softservo/angles.hpp>
#include <softservo/feature.hpp>
#include <softservo/params.hpp>

#include <cmath>
#include <vector>

namespace softservo::features {

class MomentsFeature final : public Feature, public AngleCoordinates {
 public:
  explicit MomentsFeature(const Context& ctx);
  static std::vector<ParamSpec> params();

  int dimension() const override { return dim_; }
  FeatureStatus eval(VectorCRef s, VectorRef eta, MatrixRef jac) const override;
  // Mixed units: px² (area), px (centroid), rad (orientation).
  std::string unit() const override;
  // π for the orientation row (an axis: θ and θ + π are the same), 0 for the others.
  double period(int i) const noexcept override { return i == row_orientation_ ? M_PI : 0.0; }

 private:
  // eval() for an outline without area to divide by (|area| <= min_area):
  // the area's own derivative, the centroid as the mean point, θ = θ0.
  void eval_without_area(VectorCRef s, VectorRef eta, MatrixRef jac) const;

  int n_ = 0;
  int dim_ = 0;
  int row_area_ = -1, row_centroid_ = -1, row_orientation_ = -1;
  double min_area_ = 1e-6;
  double min_anisotropy_ = 1e-6;
  double axis_ = 0.0;  // θ₀, rad
};

}  // namespace softservo::features
