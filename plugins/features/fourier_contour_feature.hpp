// Feature `fourier_contour` — the first K Fourier harmonics of a closed
// outline of N ordered points (after Navarro-Alarcon and Liu, "Fourier-based
// shape servoing", IEEE T-RO 2018).
//
// The outline is read as complex numbers in a y-up frame,
//   z_j = u_j − i v_j,   j = 0 … N−1,
// so that an outline ordered counter-clockwise on screen (the `contour`
// tracker's order; v points down) turns in the positive sense. Its harmonics
// are the discrete Fourier coefficients, normalised by N:
//
//   c_k = (1/N) Σ_j z_j e^{−2πi jk/N},
//
// so that they do not depend on N and are in pixels: a circle of radius R
// traced counter-clockwise from angle α has c_1 = R e^{iα} and nothing else.
// η is, for k = 1 … K, (Re c_k, Im c_k, Re c_−k, Im c_−k): 4K values.
// The negative harmonics carry the elongation (an ellipse with semi-axes a,
// b is c_1 = (a + b)/2, c_−1 = (a − b)/2), so a squeezed outline is seen
// from K = 1 on; `negative = false` keeps only c_1 … c_K (2K values).
// c_0 (the centroid) is left out: the harmonics are translation invariant,
// and `moments` or `distance` give the position.
//
// No normalisation of size, rotation or start point: those are exactly what
// a servo must see (squeezing changes the size, a turned object the phase).
// The phase reference is the first point, which the tracker keeps on the
// same material point from frame to frame (docs/methods.md).
//
// The points are taken as equally spaced along the outline (what `contour`
// gives: N points equally spaced by arc length); then c_k approximates the
// Fourier coefficient of the arc-length-parametrised outline. η is linear in
// s, so ∂η/∂s is a constant matrix (computed once) and exact.
//
// Needs N ≥ 2K + 1 (no harmonic aliases another). Degenerate (flagged, η and
// ∂η/∂s as always): the outline's RMS radius about its mean is below
// `min_extent` (it has collapsed: the tracker cannot have seen an outline).
#pragma once

#include <softservo/feature.hpp>
#include <softservo/params.hpp>

#include <vector>

namespace softservo::features {

class FourierContourFeature final : public Feature {
 public:
  explicit FourierContourFeature(const Context& ctx);
  static std::vector<ParamSpec> params();

  int dimension() const override { return static_cast<int>(L_.rows()); }
  FeatureStatus eval(VectorCRef s, VectorRef eta, MatrixRef jac) const override;
  std::string unit() const override { return "px"; }

 private:
  int n_ = 0;
  double min_extent_ = 1.0;
  Matrix L_;  // η = L s: dimension() × 2N
};

}  // namespace softservo::features
