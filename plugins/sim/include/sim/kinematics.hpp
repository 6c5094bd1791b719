// sim/kinematics.hpp — a 6-DOF serial arm with the Stäubli TX-60 geometry.
//
// Standard Denavit–Hartenberg chain, T_i = Rz(θ_i + offset_i) Tz(d_i) Tx(a_i) Rx(α_i):
//
//   joint  d (m)   a (m)   α        offset
//     1    0.375   0       −π/2     0        shoulder height above the base
//     2    0.020   0.290   0        −π/2     20 mm shoulder offset, upper arm
//     3    0       0       +π/2     +π/2
//     4    0.310   0       −π/2     0        forearm
//     5    0       0       +π/2     0
//     6    0.070   0       0        0        wrist centre to flange
//
// At q = 0 the arm stands straight up (flange at z = 1.045 m). The tool
// point sits `tool_offset` along the flange's z axis. Joint limits and
// joint-speed limits are the TX-60 data sheet's (J5 is asymmetric).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>

namespace softservo::sim {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct ArmGeometry {
  std::array<double, 6> d{0.375, 0.020, 0.0, 0.310, 0.0, 0.070};
  std::array<double, 6> a{0.0, 0.290, 0.0, 0.0, 0.0, 0.0};
  std::array<double, 6> alpha{-M_PI / 2, 0.0, M_PI / 2, -M_PI / 2, M_PI / 2, 0.0};
  std::array<double, 6> offset{0.0, -M_PI / 2, M_PI / 2, 0.0, 0.0, 0.0};
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();  // base in world
  double tool_offset = 0.10;                               // m along flange z
  Vector6d q_min, q_max, qd_max;                           // rad, rad/s
  static ArmGeometry tx60();
};

class ArmKinematics {
 public:
  explicit ArmKinematics(const ArmGeometry& g = ArmGeometry::tx60()) : g_(g) {}
  const ArmGeometry& geometry() const { return g_; }

  // Tool pose in the world.
  Eigen::Isometry3d forward(const Vector6d& q) const;
  // Geometric Jacobian of the tool point in world axes: [v; ω] = J q̇.
  Matrix6d jacobian(const Vector6d& q) const;
  // Both at once (cheaper).
  void forward_and_jacobian(const Vector6d& q, Eigen::Isometry3d& T, Matrix6d& J) const;

  // Damped least-squares inverse kinematics from `seed` to the pose `target`.
  // Returns true (q set) when position error < 1e-9 m and orientation error
  // < 1e-9 rad within the joint limits.
  bool inverse(const Eigen::Isometry3d& target, const Vector6d& seed, Vector6d& q) const;

  bool within_limits(const Vector6d& q) const;

 private:
  ArmGeometry g_;
};

// Orientation error e with R_target ≈ exp([e]×) R (small-angle, world axes).
Eigen::Vector3d orientation_error(const Eigen::Matrix3d& R_target, const Eigen::Matrix3d& R);

// Resolved-rate control (the paper's eq. 1 inverted): joint rates for a tool
// twist [v; ω] through the damped pseudo-inverse Jᵀ(JJᵀ + λ²I)⁻¹, with the
// damping raised smoothly only near singularities:
//   λ² = λ_max² (1 − (σ_min/ε)²) if σ_min < ε, else 0.
// Returns σ_min. No allocation.
double damped_pseudo_inverse_solve(const Matrix6d& J, const Vector6d& twist, double lambda_max, double epsilon,
                                   Vector6d& qd);

}  // namespace softservo::sim
