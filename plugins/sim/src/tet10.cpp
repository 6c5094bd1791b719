// Quadratic tetrahedron: shape functions, 4-point quadrature, neo-Hookean forces and tangent.
#include "sim/tet10.hpp"

#include <Eigen/LU>

#include <cmath>
#include <limits>

namespace softservo::sim {

namespace {
// 4-point Gauss rule on the tetrahedron: barycentric (a, b, b, b) and its
// permutations, weights 1/4 each.
constexpr double kA = 0.5854101966249685, kB = 0.1381966011250105;

Eigen::Vector4d quadrature_point(int q) {
  Eigen::Vector4d L = Eigen::Vector4d::Constant(kB);
  L[q] = kA;
  return L;
}

// ∇N_a at barycentric L, from the constant corner gradients gL (∇L_i).
Eigen::Matrix<double, 3, 10> shape_gradients(const Eigen::Matrix<double, 3, 4>& gL, const Eigen::Vector4d& L) {
  Eigen::Matrix<double, 3, 10> g;
  for (int i = 0; i < 4; ++i) g.col(i) = (4.0 * L[i] - 1.0) * gL.col(i);
  for (int e = 0; e < 6; ++e) {
    const int i = kTet10Edges[e][0], j = kTet10Edges[e][1];
    g.col(4 + e) = 4.0 * (L[i] * gL.col(j) + L[j] * gL.col(i));
  }
  return g;
}

// F = Σ_a x_a ∇N_aᵀ, entry by entry: the same sums in the same order (so
// the same bits) as accumulating the ten outer products, but GCC keeps the
// nine sums in registers instead of storing the 3×3 temporary each time
// (~3.5× faster; the residual of a tet10 body spends most of its time here).
Eigen::Matrix3d point_deformation_gradient(const Eigen::Matrix<double, 3, 10>& g,
                                           const std::array<Eigen::Vector3d, 10>& x) {
  Eigen::Matrix3d F;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0.0;
      for (int a = 0; a < 10; ++a) s += x[a][i] * g(j, a);
      F(i, j) = s;
    }
  return F;
}
}  // namespace

Eigen::Matrix<double, 10, 1> tet10_shape(const Eigen::Vector4d& L) {
  Eigen::Matrix<double, 10, 1> N;
  for (int i = 0; i < 4; ++i) N[i] = L[i] * (2.0 * L[i] - 1.0);
  for (int e = 0; e < 6; ++e) N[4 + e] = 4.0 * L[kTet10Edges[e][0]] * L[kTet10Edges[e][1]];
  return N;
}

Tet10Rest Tet10Rest::make(const std::array<int, 10>& nodes, const std::array<Eigen::Vector3d, 4>& corners) {
  const TetRest linear = TetRest::make({nodes[0], nodes[1], nodes[2], nodes[3]}, corners);
  Tet10Rest t;
  t.nodes = nodes;
  t.volume = linear.volume;
  for (int q = 0; q < kTet10QuadraturePoints; ++q) t.grad[q] = shape_gradients(linear.grad, quadrature_point(q));
  return t;
}

const std::array<double, 10>& tet10_load_shares() {
  static const std::array<double, 10> shares = [] {
    std::array<double, 10> s{};
    for (int q = 0; q < kTet10QuadraturePoints; ++q) {
      const auto N = tet10_shape(quadrature_point(q));
      for (int a = 0; a < 10; ++a) s[a] += 0.25 * N[a];
    }
    return s;
  }();
  return shares;
}

double tet10_energy(const Lame& m, const Tet10Rest& t, const std::array<Eigen::Vector3d, 10>& x) {
  const double w = 0.25 * t.volume;
  double e = 0.0;
  for (int q = 0; q < kTet10QuadraturePoints; ++q) {
    const Eigen::Matrix3d F = point_deformation_gradient(t.grad[q], x);
    const double J = F.determinant();
    if (!(J > 0)) return std::numeric_limits<double>::infinity();
    const double lnJ = std::log(J);
    e += w * (0.5 * m.mu * (F.squaredNorm() - 3.0) - m.mu * lnJ + 0.5 * m.lambda * lnJ * lnJ);
  }
  return e;
}

bool tet10_element(const Lame& m, const Tet10Rest& t, const std::array<Eigen::Vector3d, 10>& x,
                   Eigen::Matrix<double, 3, 10>& f, Eigen::Matrix<double, 30, 30>* K) {
  const double w = 0.25 * t.volume;
  f.setZero();
  if (K) K->setZero();
  for (int q = 0; q < kTet10QuadraturePoints; ++q) {
    const auto& g = t.grad[q];
    const Eigen::Matrix3d F = point_deformation_gradient(g, x);
    const double J = F.determinant();
    if (!(J > 0)) return false;
    const double lnJ = std::log(J);
    const Eigen::Matrix3d FinvT = F.inverse().transpose();
    const Eigen::Matrix3d P = m.mu * (F - FinvT) + m.lambda * lnJ * FinvT;
    f.noalias() += w * P * g;  // f_a = Σ_q w P ∇N_a
    if (K) add_neo_hookean_tangent<10>(m, w, lnJ, FinvT, g, *K);
  }
  return true;
}

}  // namespace softservo::sim
