// Upper bounds of the spectral norm ‖B‖₂ = σ_max(B) of a small square matrix,
// without an SVD: what RobustSolver's fast path multiplies into a bound of
// cond₂(Â) = ‖Â‖₂‖Â⁻¹‖₂. Internal to the SDK, not installed.
#pragma once

#include "softservo/types.hpp"

namespace softservo::detail {

// min(‖B‖_F, √(‖B‖₁‖B‖∞)) ≥ ‖B‖₂, and at most √m·‖B‖₂. O(m²).
double two_norm_bound(MatrixCRef B);

// A tight bound: with G = BᵀB (eigenvalues σ_i²),
//   ‖B‖₂⁸ = λ_max(G)⁴ ≤ ‖G⁴‖_F = (Σ σ_i¹⁶)^½ ≤ √m · ‖B‖₂⁸,
// so ‖G⁴‖_F^⅛ is at most m^(1/16) ‖B‖₂ (1.09 × at m = 4, 1.14 × at m = 8)
// and usually within 0.1 %. Three m × m products in preallocated buffers
// (O(m³), no allocation); B is scaled by its largest entry first so the
// eighth powers neither overflow nor underflow.
class TightTwoNormBound {
 public:
  explicit TightTwoNormBound(int m = 1);
  double operator()(MatrixCRef B);

 private:
  Matrix scaled_, gram_, square_;
};

}  // namespace softservo::detail
