// The polynomial regressor W(x) of the paper's eq. (5), η ≈ W(x) b, built
// per η coordinate from the monomials of each x coordinate separately:
//
//   η_i ≈ b_i0 + Σ_j Σ_{k=1..d_ij} b_ijk x_j^k
//
// `degrees` (m × n: η's m coordinates by x's n, d_ij ≥ 0) gives the highest power of x_j in η_i. The
// parameters are ordered coordinate by coordinate, then x_j, then power, so
// eq. (30) is degrees = [[3, 2], [2, 3]] with b = [b0 … b11] in the paper's
// order (b0 + b1 x1 + b2 x1² + b3 x1³ + b4 x2 + b5 x2², then b6 …).
// W is block-diagonal: row i only touches its own parameters. The
// Jacobian used online is Â = ∂(W(x) b̂)/∂x (Section III-A-1):
//   Â_ij = Σ_k k b_ijk x_j^{k−1}.
#pragma once

#include <softservo/types.hpp>

#include <vector>

namespace softservo::estimators {

class PolynomialRegressor {
 public:
  PolynomialRegressor() = default;
  // Throws softservo::Error unless degrees has rows of one length with
  // entries in 0..12.
  explicit PolynomialRegressor(std::vector<std::vector<int>> degrees);

  int task_dim() const { return m_; }
  int robot_dim() const { return n_; }
  int parameter_count() const { return l_; }
  const std::vector<std::vector<int>>& degrees() const { return degrees_; }

  // W(x), m × l (rows beyond block i are zero). [loop]-safe when W is sized.
  void regressor(VectorCRef x, MatrixRef W) const;
  // W(x) b, m entries.
  void predict(VectorCRef x, VectorCRef b, VectorRef eta) const;
  // ∂(W(x) b)/∂x, m × n. No allocation.
  void jacobian(VectorCRef x, VectorCRef b, MatrixRef A) const;

 private:
  std::vector<std::vector<int>> degrees_;
  std::vector<int> offset_;  // first parameter of each η coordinate
  int m_ = 0, n_ = 0, l_ = 0;
};

}  // namespace softservo::estimators
