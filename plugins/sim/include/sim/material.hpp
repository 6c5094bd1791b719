// sim/material.hpp — compressible neo-Hookean linear tetrahedra.
//
// Strain energy density  Ψ(F) = μ/2 (tr FᵀF − 3) − μ ln J + λ/2 (ln J)²,
// J = det F, with the Lamé constants from Young's modulus E and Poisson's
// ratio ν. It is geometrically exact (large rotations and strains), and for
// small strains it reduces to linear elasticity with E, ν — which is what the
// cantilever and patch tests check. Compression is stiffened by the ln J
// barrier, so a pushed sponge does not invert.
//
// Per element (linear shape functions N_a, constant gradient g_a = ∇N_a):
//   F = Σ_a x_a g_aᵀ,   f_a = V P(F) g_a  (gradient of the element energy),
//   P = μ (F − F⁻ᵀ) + λ ln J F⁻ᵀ,
//   K_ab = V [ μ (g_a·g_b) I + (μ − λ ln J) h_b h_aᵀ + λ h_a h_bᵀ ],  h = F⁻ᵀ g.
#pragma once

#include <Eigen/Core>

#include <array>

namespace softservo::sim {

struct Lame {
  double mu = 0.0, lambda = 0.0;
  static Lame from_young_poisson(double E, double nu) {
    return {E / (2.0 * (1.0 + nu)), E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))};
  }
};

// Rest data of one tetrahedron.
struct TetRest {
  std::array<int, 4> nodes{};
  Eigen::Matrix<double, 3, 4> grad;  // column a = ∇N_a in rest coordinates
  Eigen::Matrix3d dm_inv;            // inverse of [X1−X0, X2−X0, X3−X0]: F = Ds · dm_inv
  double volume = 0.0;
  // From the rest positions of the four nodes (volume must be > 0).
  static TetRest make(const std::array<int, 4>& nodes, const std::array<Eigen::Vector3d, 4>& X);
};

// Deformation gradient of a tet from its current node positions.
inline Eigen::Matrix3d deformation_gradient(const TetRest& t, const std::array<Eigen::Vector3d, 4>& x) {
  Eigen::Matrix3d Ds;
  Ds.col(0) = x[1] - x[0];
  Ds.col(1) = x[2] - x[0];
  Ds.col(2) = x[3] - x[0];
  return Ds * t.dm_inv;
}

// Element energy V Ψ(F). Returns +inf if J <= 0 (inverted).
double neo_hookean_energy(const Lame& m, const TetRest& t, const Eigen::Matrix3d& F);

// First Piola–Kirchhoff stress. Precondition: det F > 0.
Eigen::Matrix3d neo_hookean_stress(const Lame& m, const Eigen::Matrix3d& F);

// Element gradient (f, 3×4: column a = ∂(VΨ)/∂x_a) and, if K != nullptr,
// element stiffness (12×12, block (a, b) = ∂²(VΨ)/∂x_a∂x_b). Returns false if
// the element is inverted (J <= 0); f and K are then unspecified.
bool neo_hookean_element(const Lame& m, const TetRest& t, const Eigen::Matrix3d& F, Eigen::Matrix<double, 3, 4>& f,
                         Eigen::Matrix<double, 12, 12>* K);

// The consistent tangent of one material point, shared by every element:
// adds w [ μ (g_a·g_b) I + (μ − λ ln J) h_b h_aᵀ + λ h_a h_bᵀ ] (h = F⁻ᵀ g) to
// block (a, b) of K, for the rest gradients g (3 × n: column a = ∇N_a at the
// point) and the point's weight w (its share of the volume).
template <int N>
void add_neo_hookean_tangent(const Lame& m, double w, double lnJ, const Eigen::Matrix3d& FinvT,
                             const Eigen::Matrix<double, 3, N>& g, Eigen::Matrix<double, 3 * N, 3 * N>& K) {
  const Eigen::Matrix<double, 3, N> h = FinvT * g;  // spatial gradients
  const double c1 = w * m.mu, c2 = w * (m.mu - m.lambda * lnJ), c3 = w * m.lambda;
  // Block (a, b): c2 h_b h_aᵀ + c3 h_a h_bᵀ + c1 (∇N_a·∇N_b) I, added entry by
  // entry in the order Eigen's 3×3 expressions used (the same bits), without
  // their temporaries: ~2× faster (each refactorisation of the tet10 plates
  // runs it at 4 points of each element, 100 blocks a time).
  for (int b = 0; b < N; ++b)
    for (int a = 0; a < N; ++a) {
      const double d = c1 * (g(0, a) * g(0, b) + g(1, a) * g(1, b) + g(2, a) * g(2, b));
      for (int j = 0; j < 3; ++j) {
        const double ha_j = h(j, a), hb_j = h(j, b);
        for (int i = 0; i < 3; ++i) {
          double v = (c2 * h(i, b)) * ha_j + (c3 * h(i, a)) * hb_j;
          if (i == j) v += d;
          K(3 * a + i, 3 * b + j) += v;
        }
      }
    }
}

}  // namespace softservo::sim
