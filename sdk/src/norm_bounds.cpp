#include "norm_bounds.hpp"

#include <algorithm>
#include <cmath>

namespace softservo::detail {

double two_norm_bound(MatrixCRef B) {
  // Neither bound is always the smaller: ‖·‖_F wins for B ≈ rank one spread
  // over all entries, √(‖·‖₁‖·‖∞) for B ≈ a scaled permutation.
  const double one = B.cwiseAbs().colwise().sum().maxCoeff();
  const double inf = B.cwiseAbs().rowwise().sum().maxCoeff();
  return std::min(B.norm(), std::sqrt(one * inf));
}

TightTwoNormBound::TightTwoNormBound(int m) : scaled_(m, m), gram_(m, m), square_(m, m) {}

double TightTwoNormBound::operator()(MatrixCRef B) {
  const double scale = B.cwiseAbs().maxCoeff();
  if (!(scale > 0.0) || !std::isfinite(scale)) return scale;  // 0, or inf / NaN: nothing to bound
  scaled_ = B / scale;
  gram_.noalias() = scaled_.transpose() * scaled_;  // G, entries ≤ m
  square_.noalias() = gram_ * gram_;                // G²
  gram_.noalias() = square_ * square_;              // G⁴
  return scale * std::pow(gram_.norm(), 1.0 / 8.0);
}

}  // namespace softservo::detail
