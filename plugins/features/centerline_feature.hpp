// Feature `centerline` — a Bézier curve of low degree d fitted by least
// squares to an open outline: N points ordered from one end to the other
// (the `contour` tracker's centre line of a rod or beam).
//
// The curve is B(t) = Σ_m b_m(t) P_m, t ∈ [0, 1], with the Bernstein basis
// b_m(t) = C(d, m) t^m (1 − t)^{d−m}; η is its control points
// (P_0u, P_0v, P_1u, …, P_du, P_dv): 2(d + 1) values, px. Point j is given
// the parameter t_j and the control points minimise Σ_j ‖B(t_j) − s_j‖²,
// i.e. P = (BᵀB)⁻¹ Bᵀ S with B_jm = b_m(t_j):
//
//   parameter = "index": t_j = j/(N − 1) — right for points equally spaced
//     along the line (what `contour` gives); η is linear in s and ∂η/∂s the
//     constant (BᵀB)⁻¹Bᵀ (per coordinate);
//   parameter = "chord": t_j = (length of the polyline up to s_j) / (its
//     whole length) — for points spaced unevenly (markers along a cable).
//     Then B depends on s too: with the residuals r_j = s_j − B(t_j) and
//     M = BᵀB,
//       dP = M⁻¹ Σ_j [ b(t_j) ds_jᵀ + (b'(t_j) r_jᵀ − b(t_j) B'(t_j)ᵀ) dt_j ],
//       dt_j = Σ_i ([i < j] − t_j) dℓ_i / ℓ,  dℓ_i = g_iᵀ (ds_{i+1} − ds_i),
//     g_i the unit direction of segment i and ℓ the total length (suffix
//     sums make it O(N d²)).
//
// ends = "fixed" pins P_0 = s_0 and P_d = s_{N−1} (the curve passes through
// the end points, which stay the line's ends) and fits the interior control
// points to what remains; "free" fits all of them.
//
// Needs N ≥ d + 1. Degenerate (flagged, finite): the polyline shorter than
// `min_length` (collapsed); with "chord", two consecutive points closer than
// 1e-9 px (the parameters' derivative is undefined there: the index
// parameters are used instead) or than 5 % of the mean spacing (the
// parameters turn with the direction between them, too steeply to trust:
// still the chord parameters and their exact derivative).
#pragma once

#include <softservo/feature.hpp>
#include <softservo/params.hpp>

#include <vector>

namespace softservo::features {

class CenterlineFeature final : public Feature {
 public:
  explicit CenterlineFeature(const Context& ctx);
  static std::vector<ParamSpec> params();

  int dimension() const override { return 2 * (degree_ + 1); }
  FeatureStatus eval(VectorCRef s, VectorRef eta, MatrixRef jac) const override;
  std::string unit() const override { return "px"; }

  static constexpr int kMaxDegree = 7;
  static constexpr double kCloseFraction = 0.05;

 private:
  // Fills seg_ and t_; chord: whether chord parameters are used; total: the
  // polyline's length. True: degenerate.
  bool parameters(VectorCRef s, bool& chord, double& total) const;
  // The chord parameters' share of ∂η/∂s, from G_.
  void add_chord_terms(VectorCRef s, int nf, double total, MatrixRef jac) const;

  int n_ = 0;
  int degree_ = 3;
  bool chord_ = false;
  bool fixed_ends_ = false;
  double min_length_ = 1.0;
  // Scratch sized at construction (eval is a [loop] call: no allocation).
  mutable std::vector<double> t_, seg_;  // parameters (N), segment lengths (N − 1)
  mutable std::vector<double> G_;        // chord: ∂P/∂t_j of the fitted rows, N × rows × 2
};

}  // namespace softservo::features
