#include "pivoted_lu.hpp"

#include <cmath>
#include <utility>

namespace softservo::detail {

PivotedLu::PivotedLu(int m) : lu_(m, m), perm_(m), inverse_(m, m), unit_(m) {}

bool PivotedLu::factor(MatrixCRef A) {
  const Eigen::Index n = lu_.rows();
  lu_ = A;  // same size as at construction: no allocation
  for (Eigen::Index i = 0; i < n; ++i) perm_(i) = static_cast<int>(i);
  for (Eigen::Index k = 0; k < n; ++k) {
    Eigen::Index p = k;
    for (Eigen::Index i = k + 1; i < n; ++i)
      if (std::abs(lu_(i, k)) > std::abs(lu_(p, k))) p = i;
    const double pivot = lu_(p, k);
    if (pivot == 0.0 || !std::isfinite(pivot)) return false;
    if (p != k) {
      lu_.row(k).swap(lu_.row(p));
      std::swap(perm_(k), perm_(p));
    }
    for (Eigen::Index i = k + 1; i < n; ++i) lu_(i, k) /= pivot;
    // Schur complement, column by column (the storage is column-major).
    for (Eigen::Index j = k + 1; j < n; ++j) {
      const double a = lu_(k, j);
      if (a == 0.0) continue;
      for (Eigen::Index i = k + 1; i < n; ++i) lu_(i, j) -= lu_(i, k) * a;
    }
  }
  return true;
}

void PivotedLu::solve(VectorCRef y, VectorRef u) const {
  const Eigen::Index n = lu_.rows();
  for (Eigen::Index i = 0; i < n; ++i) u(i) = y(perm_(i));
  // L (unit diagonal) then U, in place.
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = j + 1; i < n; ++i) u(i) -= lu_(i, j) * u(j);
  for (Eigen::Index j = n - 1; j >= 0; --j) {
    u(j) /= lu_(j, j);
    for (Eigen::Index i = 0; i < j; ++i) u(i) -= lu_(i, j) * u(j);
  }
}

const Matrix& PivotedLu::inverse() {
  const Eigen::Index n = lu_.rows();
  for (Eigen::Index j = 0; j < n; ++j) {  // A x = e_j; solve() permutes e_j itself
    unit_.setZero();
    unit_(j) = 1.0;
    solve(unit_, inverse_.col(j));
  }
  return inverse_;
}

}  // namespace softservo::detail
