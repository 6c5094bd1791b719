// Neo-Hookean tetrahedron: energy, stress, gradient and consistent tangent.
#include "sim/material.hpp"

#include <Eigen/LU>

#include <cmath>
#include <limits>

namespace softservo::sim {

TetRest TetRest::make(const std::array<int, 4>& nodes, const std::array<Eigen::Vector3d, 4>& X) {
  TetRest t;
  t.nodes = nodes;
  Eigen::Matrix3d Dm;
  Dm << X[1] - X[0], X[2] - X[0], X[3] - X[0];
  t.volume = Dm.determinant() / 6.0;
  const Eigen::Matrix3d B = Dm.inverse();  // rows: gradients of N_1..N_3
  t.dm_inv = B;
  for (int a = 1; a < 4; ++a) t.grad.col(a) = B.row(a - 1).transpose();
  t.grad.col(0) = -(t.grad.col(1) + t.grad.col(2) + t.grad.col(3));
  return t;
}

double neo_hookean_energy(const Lame& m, const TetRest& t, const Eigen::Matrix3d& F) {
  const double J = F.determinant();
  if (!(J > 0)) return std::numeric_limits<double>::infinity();
  const double lnJ = std::log(J);
  return t.volume * (0.5 * m.mu * (F.squaredNorm() - 3.0) - m.mu * lnJ + 0.5 * m.lambda * lnJ * lnJ);
}

Eigen::Matrix3d neo_hookean_stress(const Lame& m, const Eigen::Matrix3d& F) {
  const double J = F.determinant();
  const Eigen::Matrix3d FinvT = F.inverse().transpose();
  return m.mu * (F - FinvT) + m.lambda * std::log(J) * FinvT;
}

bool neo_hookean_element(const Lame& m, const TetRest& t, const Eigen::Matrix3d& F, Eigen::Matrix<double, 3, 4>& f,
                         Eigen::Matrix<double, 12, 12>* K) {
  const double J = F.determinant();
  if (!(J > 0)) return false;
  const double lnJ = std::log(J);
  const Eigen::Matrix3d FinvT = F.inverse().transpose();
  const Eigen::Matrix3d P = m.mu * (F - FinvT) + m.lambda * lnJ * FinvT;
  // f_a = V P g_a with g_1..3 = rows of dm_inv, f_0 = −(f_1 + f_2 + f_3).
  const Eigen::Matrix3d H = t.volume * P * t.dm_inv.transpose();
  f.rightCols<3>() = H;
  f.col(0) = -H.rowwise().sum();
  if (K) {
    K->setZero();
    add_neo_hookean_tangent<4>(m, t.volume, lnJ, FinvT, t.grad, *K);
  }
  return true;
}

}  // namespace softservo::sim
