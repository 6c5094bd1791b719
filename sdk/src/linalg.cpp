// The saturation of eq. (29), per-coordinate parameters and the condition
// number (RobustSolver is in robust_solver.cpp).
#include "softservo/linalg.hpp"

#include "softservo/settings.hpp"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>

namespace softservo {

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
  const Doubles v = detail::Access::numbers(p, key);
  if (v.size() == 1) return Vector::Constant(m, v[0]);
  if (static_cast<int>(v.size()) != m)
    throw ConfigError(key,
                      key + " must have 1 or m = " + std::to_string(m) + " entries, got " + std::to_string(v.size()));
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
