// TX-60 forward kinematics, geometric Jacobian, inverse kinematics, DLS.
#include "sim/kinematics.hpp"

#include <Eigen/SVD>

#include <cmath>

namespace softservo::sim {

namespace {
constexpr double deg = M_PI / 180.0;

Eigen::Isometry3d dh(double theta, double d, double a, double alpha) {
  const double ct = std::cos(theta), st = std::sin(theta), ca = std::cos(alpha), sa = std::sin(alpha);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0, sa, ca;
  T.translation() << a * ct, a * st, d;
  return T;
}
}  // namespace

ArmGeometry ArmGeometry::tx60() {
  ArmGeometry g;
  g.q_min << -180 * deg, -127.5 * deg, -142.5 * deg, -270 * deg, -121 * deg, -270 * deg;
  g.q_max << 180 * deg, 127.5 * deg, 142.5 * deg, 270 * deg, 133.5 * deg, 270 * deg;
  g.qd_max << 435 * deg, 410 * deg, 540 * deg, 995 * deg, 1065 * deg, 1445 * deg;
  return g;
}

void ArmKinematics::forward_and_jacobian(const Vector6d& q, Eigen::Isometry3d& T, Matrix6d& J) const {
  std::array<Eigen::Vector3d, 6> z, o;  // joint axes and origins in the world
  Eigen::Isometry3d A = g_.base;
  for (int i = 0; i < 6; ++i) {
    z[i] = A.linear().col(2);
    o[i] = A.translation();
    A = A * dh(q[i] + g_.offset[i], g_.d[i], g_.a[i], g_.alpha[i]);
  }
  A.translation() += A.linear().col(2) * g_.tool_offset;
  T = A;
  for (int i = 0; i < 6; ++i) {
    J.block<3, 1>(0, i) = z[i].cross(T.translation() - o[i]);
    J.block<3, 1>(3, i) = z[i];
  }
}

Eigen::Isometry3d ArmKinematics::forward(const Vector6d& q) const {
  Eigen::Isometry3d T;
  Matrix6d J;
  forward_and_jacobian(q, T, J);
  return T;
}

Matrix6d ArmKinematics::jacobian(const Vector6d& q) const {
  Eigen::Isometry3d T;
  Matrix6d J;
  forward_and_jacobian(q, T, J);
  return J;
}

bool ArmKinematics::within_limits(const Vector6d& q) const {
  return (q.array() >= g_.q_min.array()).all() && (q.array() <= g_.q_max.array()).all();
}

Eigen::Vector3d orientation_error(const Eigen::Matrix3d& Rt, const Eigen::Matrix3d& R) {
  // Exact axis-angle of Rt Rᵀ (world axes).
  const Eigen::AngleAxisd aa(Rt * R.transpose());
  return aa.axis() * aa.angle();
}

double damped_pseudo_inverse_solve(const Matrix6d& J, const Vector6d& twist, double lambda_max, double epsilon,
                                   Vector6d& qd) {
  const Eigen::JacobiSVD<Matrix6d> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vector6d& s = svd.singularValues();
  const double smin = s[5];
  double lambda2 = 0.0;
  if (smin < epsilon) lambda2 = lambda_max * lambda_max * (1.0 - (smin / epsilon) * (smin / epsilon));
  const Vector6d y = svd.matrixU().transpose() * twist;
  Vector6d w;
  for (int i = 0; i < 6; ++i) w[i] = s[i] / (s[i] * s[i] + lambda2 + 1e-300) * y[i];
  qd = svd.matrixV() * w;
  return smin;
}

bool ArmKinematics::inverse(const Eigen::Isometry3d& target, const Vector6d& seed, Vector6d& q) const {
  q = seed;
  Eigen::Isometry3d T;
  Matrix6d J;
  for (int it = 0; it < 500; ++it) {
    forward_and_jacobian(q, T, J);
    Vector6d e;
    e.head<3>() = target.translation() - T.translation();
    e.tail<3>() = orientation_error(target.linear(), T.linear());
    if (e.head<3>().norm() < 1e-10 && e.tail<3>().norm() < 1e-10) return within_limits(q);
    // Limit the step for robustness far from the solution.
    const double n = e.norm();
    if (n > 0.1) e *= 0.1 / n;
    Vector6d dq;
    damped_pseudo_inverse_solve(J, e, 0.05, 0.05, dq);
    q += dq;
  }
  forward_and_jacobian(q, T, J);
  return (target.translation() - T.translation()).norm() < 1e-9 &&
         orientation_error(target.linear(), T.linear()).norm() < 1e-9 && within_limits(q);
}

}  // namespace softservo::sim
