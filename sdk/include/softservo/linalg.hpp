// softservo/linalg.hpp — numerics every control law needs: a robust inverse
// of Â (never a raw inverse) and the saturation of eq. (29).
#pragma once

#include "softservo/params.hpp"
#include "softservo/types.hpp"

#include <memory>

namespace softservo {

// Solves Â u = y for square Â, and in the least-squares sense for an m × n Â
// with m > n (u = Â⁺ y, the minimum of ‖Â u − y‖; API minor 9). Singular
// values below
// σ_max / max_condition are damped (Tikhonov: σ / (σ² + λ²) with
// λ = σ_max / max_condition) instead of inverted, so a near-singular Â
// gives a bounded u. A non-finite or zero Â gives u = 0.
//
// How, and why it is cheap: most cycles see a well-conditioned Â, where no
// singular value is damped and the SVD solution is just Â⁻¹ y. So solve()
// first factors Â by LU with partial pivoting and computes a proven upper
// bound of cond₂(Â) from Â and its inverse; when that bound is below
// max_condition (and 1e6) by a margin of 1e-4, u comes from the LU (a few
// hundred flops at m = 4). Everywhere else — near singular, or not provably
// clear of it — it falls back to the damped SVD. The fast path is taken only
// where the SVD would not have damped, so the return value is the same as
// with the SVD alone, and u agrees with it to rounding (order
// cond₂(Â) · 1e-16, relative). A non-square Â always takes the damped SVD
// (thin: U is m × n), so Â Â⁺ — damped or not — is symmetric, which the
// passivity laws' energy balance at m > n relies on (docs/methods.md).
//
// Construct (and resize) outside the loop: solve() reuses its buffers and
// does not allocate.
class RobustSolver {
 public:
  // automatic: LU where provably well conditioned, else SVD (the default).
  // svd: always the SVD — the reference the fast path is measured and
  // tested against (bench_methods_cycle prints both).
  enum class Method { automatic, svd };
  // How the last solve() went: none (Â or y not finite: u = 0), lu, svd.
  enum class Path { none, lu, svd };

  explicit RobustSolver(int m = 1, double max_condition = 1e4);
  // For an m × n Â (m ≥ n; m = n is the square solver above). Since API minor 9.
  RobustSolver(int m, int n, double max_condition);
  ~RobustSolver();
  RobustSolver(RobustSolver&&) noexcept;
  RobustSolver& operator=(RobustSolver&&) noexcept;

  void resize(int m);
  void resize(int m, int n);  // since API minor 9
  void set_max_condition(double k) { max_condition_ = k; }
  double max_condition() const { return max_condition_; }
  void set_method(Method method) { method_ = method; }
  Method method() const { return method_; }

  // [loop] Returns true when damping was applied (Â near singular, or not
  // finite). Â is m × n as constructed, y has m entries, u has n; any other
  // size gives u = 0 (and true) instead of a resize.
  bool solve(MatrixCRef A, VectorCRef y, VectorRef u);
  Path last_path() const { return last_path_; }

  // Condition number σ_max / σ_min of the last solved Â (inf if singular).
  // After an LU solve it is computed here, on first call, by an SVD of that
  // Â (no allocation): the fast path itself never needs it.
  double last_condition() const;

 private:
  bool try_solve_by_lu(VectorCRef y, VectorRef u);  // true: solved, not damped
  bool solve_by_svd(VectorCRef y, VectorRef u);     // returns solve()'s value
  void set_condition(double condition, Path path);

  struct Impl;
  std::unique_ptr<Impl> impl_;
  double max_condition_;
  Method method_ = Method::automatic;
  Path last_path_ = Path::none;
  mutable double last_condition_ = 1.0;  // NaN: not computed yet (LU path)
};

// Element-wise sat(slope · e) clipped to [−r_i, r_i] (eq. 29). `limit` has one
// entry per coordinate, or a single entry used for all.
void saturate(VectorCRef e, double slope, VectorCRef limit, VectorRef out);

// [loop] The velocity limit of every law and of the host's safety layer.
// When some |u_i| > limit_i, scales the whole of u by
// κ = min_i limit_i / |u_i| (the direction is kept), then clamps every
// coordinate to [−limit_i, limit_i]: the product u_i·κ can round one ulp
// above the limit (50.00000000000001 against 50), and a robot or server that
// checks |u_i| <= limit_i exactly would refuse it. Afterwards |u_i| <= limit_i
// holds exactly, as doubles, for every coordinate that has a limit.
// Coordinates i >= limit.size(), and limits of +inf, are not limited; a
// limit must be >= 0 (0 holds that coordinate at rest). Returns κ ∈ [0, 1]
// (1 = untouched). u must be finite.
double scale_into_limits(VectorRef u, VectorCRef limit);

// Deprecated: a parameter declared scalar_ok, broadcast to m entries (one
// value for all coordinates, or exactly m values, else ConfigError naming
// the key). A settings struct's PerCoordinate member does this with expand().
SOFTSERVO_DEPRECATED_PARAMS Vector per_coordinate(const Params& p, const std::string& key, int m);

// Condition number σ_max / σ_min of a matrix, over its min(rows, cols)
// singular values: for the m × n Â of m > n, of its n (allocates: not for
// the loop).
double condition_number(MatrixCRef A);

}  // namespace softservo
