// Secant (L-BFGS) correction of the kept factorisation: the stale tangent
// K0 serves as the initial inverse Hessian H0 = K0⁻¹, and each accepted step
// since its factorisation adds what the residual showed about the current
// one. With pairs (s_i, y_i), ρ_i = 1 / (y_iᵀ s_i), the direction −H r is the
// two-loop recursion:
//     q = r;  for i newest → oldest:  α_i = ρ_i s_iᵀ q,  q −= α_i y_i
//     z = K0⁻¹ q  (one back-substitution, the contact correction included)
//     for i oldest → newest:  β = ρ_i y_iᵀ z,  z += (α_i − β) s_i
// so an iteration costs what a modified-Newton one does (one back-
// substitution and one residual) plus 4 m dot products of the free dofs.
// Where the tangent has not changed since the factorisation, y = K0 s and H
// stays K0⁻¹ (the direction is the modified-Newton one); where it has, the
// pairs carry the change, so the steps contract better and the refresh test
// (solver.cpp, wants_refresh) calls for a refactorisation later.
//
// The pairs are kept across solve() calls (a step's tangent is close to the
// last one's: only the grasps moved) and dropped whenever the factorisation
// is replaced. Everything is sized at setup: nothing allocates.
#include "sim/solver.hpp"

#include <algorithm>

namespace sim {

void QuasiStaticSolver::size_secant_pairs() {
  const int m = options_.tangent == Tangent::Adaptive ? std::max(0, options_.secant_pairs) : 0;
  secant_s_.setZero(n_free_, m);
  secant_y_.setZero(n_free_, m);
  secant_rho_.setZero(m);
  secant_alpha_.setZero(m);
  secant_q_.setZero(m > 0 ? n_free_ : 0);
  secant_count_ = 0;
  secant_newest_ = -1;
}

void QuasiStaticSolver::record_secant_pair(double alpha) {
  const int m = static_cast<int>(secant_s_.cols());
  if (m == 0) return;
  const int j = (secant_newest_ + 1) % m;
  secant_s_.col(j) = alpha * dx_;
  secant_y_.col(j) = r_trial_ - r_;
  const double sy = secant_s_.col(j).dot(secant_y_.col(j));
  // A pair without positive curvature (a contact kink, an unstable
  // direction) would make H indefinite: it is not kept.
  if (!(sy > 1e-12 * secant_s_.col(j).norm() * secant_y_.col(j).norm())) return;
  secant_rho_[j] = 1.0 / sy;
  secant_newest_ = j;
  secant_count_ = std::min(secant_count_ + 1, m);
}

void QuasiStaticSolver::secant_direction() {
  const int m = static_cast<int>(secant_s_.cols());
  dx_ = r_;
  for (int k = 0, j = secant_newest_; k < secant_count_; ++k, j = (j + m - 1) % m) {
    secant_alpha_[j] = secant_rho_[j] * secant_s_.col(j).dot(dx_);
    dx_ -= secant_alpha_[j] * secant_y_.col(j);
  }
  apply_kept_inverse();
  for (int k = secant_count_ - 1; k >= 0; --k) {
    const int j = (secant_newest_ + m - k) % m;
    const double beta = secant_rho_[j] * secant_y_.col(j).dot(dx_);
    dx_ += (secant_alpha_[j] - beta) * secant_s_.col(j);
  }
  dx_ = -dx_;
}

}  // namespace sim
