// softservo/linalg.hpp — numerics every control law needs: a robust inverse
// of Â (never a raw inverse: docs/architecture.md §7) and the saturation of eq. (29).
#pragma once

#include "softservo/params.hpp"
#include "softservo/types.hpp"

#include <memory>

namespace softservo {

// Solves Â u = y for square Â by SVD. Singular values below
// σ_max / max_condition are damped (Tikhonov: σ / (σ² + λ²) with
// λ = σ_max / max_condition) instead of inverted, so a near-singular Â
// gives a bounded u. A non-finite or zero Â gives u = 0.
//
// Construct (and resize) outside the loop: solve() reuses its buffers and
// does not allocate.
class RobustSolver {
 public:
  explicit RobustSolver(int m = 1, double max_condition = 1e4);
  ~RobustSolver();
  RobustSolver(RobustSolver&&) noexcept;
  RobustSolver& operator=(RobustSolver&&) noexcept;

  void resize(int m);
  void set_max_condition(double k) { max_condition_ = k; }
  double max_condition() const { return max_condition_; }

  // [loop] Returns true when damping was applied (Â near singular, or not
  // finite). u must have Â's size.
  bool solve(MatrixCRef A, VectorCRef y, VectorRef u);

  // Condition number σ_max / σ_min of the last solved Â (inf if singular).
  double last_condition() const { return last_condition_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double max_condition_;
  double last_condition_ = 1.0;
};

// Element-wise sat(slope · e) clipped to [−r_i, r_i] (eq. 29). `limit` has one
// entry per coordinate, or a single entry used for all.
void saturate(VectorCRef e, double slope, VectorCRef limit, VectorRef out);

// A parameter declared scalar_ok, broadcast to m entries: one value for all
// coordinates, or exactly m values (else ConfigError naming the key).
Vector per_coordinate(const Params& p, const std::string& key, int m);

// Condition number of a square matrix (allocates: not for the loop).
double condition_number(MatrixCRef A);

}  // namespace softservo
