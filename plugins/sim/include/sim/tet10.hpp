// sim/tet10.hpp — the quadratic (10-node) tetrahedron, for bending.
//
// Linear tetrahedra have a constant strain: a bent bar can only be
// represented by a staircase of sheared elements, which stores shear energy
// the real bar does not have (shear locking), so they need very fine meshes
// in bending. A quadratic displacement field has a linearly varying strain
// through each element and represents bending with a few elements through
// the thickness.
//
// Nodes: the four corners, then the mid-edge nodes of the edges
// (0,1) (1,2) (0,2) (0,3) (1,3) (2,3). Straight edges (mid-edge nodes at the
// edge midpoints at rest), so the rest geometry is affine and the shape
// functions in barycentric coordinates L are
//   corners N_i = L_i (2 L_i − 1),   edge (i,j): N_ij = 4 L_i L_j.
// Integration: the 4-point Gauss rule (exact for degree 2: the linear
// elastic stiffness and the consistent body force exactly), applied to the
// same neo-Hookean law as the linear element (material.hpp), each point with
// a quarter of the volume.
#pragma once

#include "sim/material.hpp"

#include <Eigen/Core>

#include <array>

namespace softservo::sim {

inline constexpr int kTet10QuadraturePoints = 4;
// The corner pair of each mid-edge node 4..9.
inline constexpr std::array<std::array<int, 2>, 6> kTet10Edges{{{0, 1}, {1, 2}, {0, 2}, {0, 3}, {1, 3}, {2, 3}}};

struct Tet10Rest {
  std::array<int, 10> nodes{};
  // Column a = ∇N_a (rest coordinates) at each quadrature point.
  std::array<Eigen::Matrix<double, 3, 10>, kTet10QuadraturePoints> grad;
  double volume = 0.0;
  // From the corner rest positions (positive volume); the mid-edge nodes
  // are at the edge midpoints.
  static Tet10Rest make(const std::array<int, 10>& nodes, const std::array<Eigen::Vector3d, 4>& corners);
};

// The integrals ∫ N_a dV / V: the share of a uniform body force each node
// carries (corners −1/20, mid-edge nodes 1/5: consistent, not lumped).
const std::array<double, 10>& tet10_load_shares();

// Element energy Σ_q (V/4) Ψ(F_q); +inf if any point is inverted.
double tet10_energy(const Lame& m, const Tet10Rest& t, const std::array<Eigen::Vector3d, 10>& x);

// Element gradient (f, column a = ∂W_e/∂x_a) and, if K != nullptr, its
// stiffness (30 × 30). Returns false if a quadrature point is inverted.
bool tet10_element(const Lame& m, const Tet10Rest& t, const std::array<Eigen::Vector3d, 10>& x,
                   Eigen::Matrix<double, 3, 10>& f, Eigen::Matrix<double, 30, 30>* K);

// Shape function values at barycentric coordinates L (sum 1).
Eigen::Matrix<double, 10, 1> tet10_shape(const Eigen::Vector4d& L);

}  // namespace softservo::sim
