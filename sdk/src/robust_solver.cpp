// RobustSolver: Â u = y by LU where Â is provably well conditioned, by the
// damped SVD everywhere else (linalg.hpp says what the caller sees).
#include "norm_bounds.hpp"
#include "pivoted_lu.hpp"
#include "softservo/linalg.hpp"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>

namespace softservo {

namespace {

// Why a proven bound and not an estimate: the LU path may be taken only
// where the SVD would not have damped, i.e. where cond₂(Â) ≤ max_condition.
// The usual LU condition estimators (Hager/Higham) give a *lower* bound of
// ‖Â⁻¹‖₁, which cannot prove that. For the small m of a task space the
// explicit inverse costs only m more triangular solve pairs, and an upper
// bound of ‖Â‖₂ times one of ‖Â⁻¹‖₂ (norm_bounds.hpp) bounds cond₂(Â) from
// above: first the O(m²) one (at most m × cond₂), and only when that is not
// enough but the tight one could be, the tight one (at most m^⅛ × cond₂).

// The bound must clear the limit by this factor. The bound's own rounding is
// of order cond · ε ≤ 1e6 · 1e-16 (the inverse) and the SVD's decision
// σ_min < σ_max/max_condition is off by order cond · ε too, so 1e-4 is a
// million times what either could need: the LU path never runs in a cycle
// the SVD would have flagged near_singular, nor anywhere near one.
constexpr double kConditionMargin = 1.0 + 1e-4;
// Above this condition number the LU and SVD solutions of the same system
// could differ by more than cond · ε ≈ 1e-10 relative: leave such Â to the
// SVD even when max_condition allows it, so the path taken never shows in u.
constexpr double kMaxFastCondition = 1e6;

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

struct RobustSolver::Impl {
  Eigen::JacobiSVD<Matrix> svd;
  Vector tmp;
  // JacobiSVD::compute takes a const Matrix&: handing it a Ref would build a
  // temporary Matrix (a heap allocation) every solve. Copy into this instead.
  // It also keeps the last Â for last_condition() after an LU solve.
  Matrix work;
  detail::PivotedLu lu;
  detail::TightTwoNormBound tight_bound;
  explicit Impl(int m)
      : svd(m, m, Eigen::ComputeFullU | Eigen::ComputeFullV), tmp(m), work(m, m), lu(m), tight_bound(m) {}
  // m × n, m > n: the thin SVD (U is m × n), no LU.
  Impl(int m, int n)
      : svd(m, n, Eigen::ComputeThinU | Eigen::ComputeThinV), tmp(n), work(m, n), lu(1), tight_bound(1) {}
  bool square() const { return work.rows() == work.cols(); }

  // Whether cond₂(work) ≤ limit is proven from the LU of work.
  bool provably_conditioned(double limit) {
    const Matrix& inverse = lu.inverse();
    const double quick = detail::two_norm_bound(work) * detail::two_norm_bound(inverse);
    if (quick * kConditionMargin <= limit) return true;
    if (!(quick * kConditionMargin <= limit * static_cast<double>(work.rows())))
      return false;  // cond₂ ≥ quick / m: the tight bound cannot pass either (or quick is NaN)
    const double tight = tight_bound(work) * tight_bound(inverse);
    return tight * kConditionMargin <= limit;
  }
};

RobustSolver::RobustSolver(int m, double max_condition)
    : impl_(std::make_unique<Impl>(m)), max_condition_(max_condition) {}
RobustSolver::RobustSolver(int m, int n, double max_condition)
    : impl_(m == n ? std::make_unique<Impl>(m) : std::make_unique<Impl>(m, n)), max_condition_(max_condition) {}
RobustSolver::~RobustSolver() = default;
RobustSolver::RobustSolver(RobustSolver&&) noexcept = default;
RobustSolver& RobustSolver::operator=(RobustSolver&&) noexcept = default;

void RobustSolver::resize(int m) { impl_ = std::make_unique<Impl>(m); }
void RobustSolver::resize(int m, int n) { impl_ = m == n ? std::make_unique<Impl>(m) : std::make_unique<Impl>(m, n); }

bool RobustSolver::solve(MatrixCRef A, VectorCRef y, VectorRef u) {
  if (!A.allFinite() || !y.allFinite()) {
    u.setZero();
    set_condition(kInf, Path::none);
    return true;
  }
  // A Â, y or u of another size than the solver was made for (a square
  // solver handed an m × n Â) is refused, not resized: resizing allocates,
  // and the SVD's products would not fit.
  if (A.rows() != impl_->work.rows() || A.cols() != impl_->work.cols() || y.size() != A.rows() ||
      u.size() != A.cols()) {
    u.setZero();
    set_condition(kInf, Path::none);
    return true;
  }
  impl_->work = A;  // same size as at construction/resize: no allocation
  if (method_ == Method::automatic && impl_->square() && try_solve_by_lu(y, u)) return false;
  return solve_by_svd(y, u);
}

bool RobustSolver::try_solve_by_lu(VectorCRef y, VectorRef u) {
  if (!impl_->lu.factor(impl_->work)) return false;
  if (!impl_->provably_conditioned(std::min(max_condition_, kMaxFastCondition))) return false;
  impl_->lu.solve(y, u);
  if (!u.allFinite()) return false;       // overflow: let the SVD path decide (it zeroes u)
  set_condition(std::nan(""), Path::lu);  // the exact value is computed on demand
  return true;
}

bool RobustSolver::solve_by_svd(VectorCRef y, VectorRef u) {
  auto& svd = impl_->svd;
  svd.compute(impl_->work);
  const auto& sigma = svd.singularValues();
  const double smax = sigma(0);
  if (!(smax > 0.0)) {
    u.setZero();
    set_condition(kInf, Path::svd);
    return true;
  }
  const double smin = sigma(sigma.size() - 1);
  set_condition(smin > 0.0 ? smax / smin : kInf, Path::svd);
  const double floor = smax / max_condition_;
  bool damped = false;
  auto& tmp = impl_->tmp;
  tmp.noalias() = svd.matrixU().transpose() * y;
  for (Eigen::Index i = 0; i < sigma.size(); ++i) {
    const double s = sigma(i);
    if (s >= floor) {
      tmp(i) /= s;
    } else {
      tmp(i) *= s / (s * s + floor * floor);
      damped = true;
    }
  }
  u.noalias() = svd.matrixV() * tmp;
  if (!u.allFinite()) {  // Â so small (e.g. 1e-300·I) that σ⁻¹·y overflows
    u.setZero();
    return true;
  }
  return damped;
}

void RobustSolver::set_condition(double condition, Path path) {
  last_condition_ = condition;
  last_path_ = path;
}

double RobustSolver::last_condition() const {
  if (std::isnan(last_condition_)) {  // the last solve was by LU: σ_max/σ_min of its Â now
    auto& svd = impl_->svd;
    svd.compute(impl_->work);
    const auto& s = svd.singularValues();
    last_condition_ = s(s.size() - 1) > 0.0 ? s(0) / s(s.size() - 1) : kInf;
  }
  return last_condition_;
}

}  // namespace softservo
