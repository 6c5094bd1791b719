// LU factorisation with partial pivoting of a small square matrix, its
// solves and its explicit inverse, in preallocated buffers: the fast path of
// RobustSolver (robust_solver.cpp). Internal to the SDK, not installed.
#pragma once

#include "softservo/types.hpp"

namespace softservo::detail {

class PivotedLu {
 public:
  explicit PivotedLu(int m = 1);

  // Factors P·A = L·U (A must be m × m). False when a pivot is zero or not
  // finite (A singular, or too large to factor): then nothing else may be used.
  bool factor(MatrixCRef A);

  // u = A⁻¹ y from the last successful factor(); u must not alias y.
  void solve(VectorCRef y, VectorRef u) const;

  // A⁻¹ of the last successful factor(), column by column from e_j: O(m³),
  // no allocation. Valid until the next call.
  const Matrix& inverse();

 private:
  Matrix lu_;             // L (unit, strictly below the diagonal) and U, in place
  Eigen::VectorXi perm_;  // row i of P·A is row perm_(i) of A
  Matrix inverse_;
  Vector unit_;  // e_j, the right-hand side of column j of A⁻¹
};

}  // namespace softservo::detail
