// Robust inversion of Â by SVD with Tikhonov damping of small singular values.
#include "softservo/linalg.hpp"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>

namespace softservo {

struct RobustSolver::Impl {
  Eigen::JacobiSVD<Matrix> svd;
  Vector tmp;
  // JacobiSVD::compute takes a const Matrix&: handing it a Ref would build a
  // temporary Matrix (a heap allocation) every solve. Copy into this instead.
  Matrix work;
  explicit Impl(int m) : svd(m, m, Eigen::ComputeFullU | Eigen::ComputeFullV), tmp(m), work(m, m) {}
};

RobustSolver::RobustSolver(int m, double max_condition)
    : impl_(std::make_unique<Impl>(m)), max_condition_(max_condition) {}
RobustSolver::~RobustSolver() = default;
RobustSolver::RobustSolver(RobustSolver&&) noexcept = default;
RobustSolver& RobustSolver::operator=(RobustSolver&&) noexcept = default;

void RobustSolver::resize(int m) { impl_ = std::make_unique<Impl>(m); }

bool RobustSolver::solve(MatrixCRef A, VectorCRef y, VectorRef u) {
  if (!A.allFinite() || !y.allFinite()) {
    u.setZero();
    last_condition_ = std::numeric_limits<double>::infinity();
    return true;
  }
  auto& svd = impl_->svd;
  impl_->work = A;  // same size as at construction/resize: no allocation
  svd.compute(impl_->work);
  const auto& sigma = svd.singularValues();
  const double smax = sigma(0);
  if (!(smax > 0.0)) {
    u.setZero();
    last_condition_ = std::numeric_limits<double>::infinity();
    return true;
  }
  const double smin = sigma(sigma.size() - 1);
  last_condition_ = smin > 0.0 ? smax / smin : std::numeric_limits<double>::infinity();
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

void saturate(VectorCRef e, double slope, VectorCRef limit, VectorRef out) {
  for (Eigen::Index i = 0; i < e.size(); ++i) {
    const double r = limit.size() == 1 ? limit(0) : limit(i);
    out(i) = std::clamp(slope * e(i), -r, r);
  }
}

double scale_into_limits(VectorRef u, VectorCRef limit) {
  const Eigen::Index n = std::min(u.size(), limit.size());
  double kappa = 1.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double mag = std::fabs(u(i));
    if (mag > limit(i)) kappa = std::min(kappa, limit(i) / mag);
  }
  if (kappa >= 1.0) return 1.0;
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    u(i) *= kappa;
    if (i < n) u(i) = std::clamp(u(i), -limit(i), limit(i));  // the one-ulp overshoot of the product
  }
  return kappa;
}

Vector per_coordinate(const Params& p, const std::string& key, int m) {
  const Doubles v = p.get_doubles(key);
  if (v.size() == 1) return Vector::Constant(m, v[0]);
  if (static_cast<int>(v.size()) != m)
    throw ConfigError(key, key + " must have 1 or m = " + std::to_string(m) + " entries, got " +
                               std::to_string(v.size()));
  return Eigen::Map<const Vector>(v.data(), m);
}

double condition_number(MatrixCRef A) {
  Eigen::JacobiSVD<Matrix> svd(A);
  const auto& s = svd.singularValues();
  if (s.size() == 0) return 1.0;
  const double smin = s(s.size() - 1);
  return smin > 0.0 ? s(0) / smin : std::numeric_limits<double>::infinity();
}

}  // namespace softservo
