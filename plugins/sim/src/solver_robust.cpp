// The careful Newton for the steps the fast solve cannot take: fresh and
// stabilised tangents, an energy line search (used by ElasticBody's continuation).
#include "sim/solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace softservo::sim {

double QuasiStaticSolver::potential(const Eigen::VectorXd& x, const Eigen::VectorXd& f_ext) const {
  const double w = energy(x);
  return std::isfinite(w) ? w - f_ext.dot(x) : std::numeric_limits<double>::infinity();
}

bool QuasiStaticSolver::is_stable(const Eigen::VectorXd& x) {
  const bool ok = factorize(x) && ldlt_->min_pivot() > 0;
  tangent_valid_ = false;  // factorised at x, which need not be the next solve's start
  return ok;
}

bool QuasiStaticSolver::factorize_shifted(double shift) {
  double* v = K_.valuePtr();
  std::copy(K_values_.data(), K_values_.data() + K_values_.size(), v);
  if (shift > 0) {
    double dmax = 0.0;
    for (int k : diagonal_slots_) dmax = std::max(dmax, std::abs(v[k]));
    for (int k : diagonal_slots_) v[k] += shift * dmax;
  }
  ldlt_->factorize_in_place(K_);
  ++factorizations_total_;
  // LDLᵀ without pivoting: positive definite iff every pivot is positive.
  return ldlt_->info() == Eigen::Success && ldlt_->min_pivot() > 0;
}

SolveStats QuasiStaticSolver::solve_robust(Eigen::VectorXd& x, const Eigen::VectorXd& f_ext) {
  SolveStats st;
  const double tol = absolute_tolerance();
  double rnorm = residual(x, f_ext, r_);
  st.residual = rnorm;
  if (!std::isfinite(rnorm)) {
    st.failure = "an element is inverted at the start of the step";
    return st;
  }
  double pi = potential(x, f_ext);
  tangent_valid_ = false;  // the factorisation below may be shifted: never reuse it in solve()
  for (int it = 0; it < options_.max_iterations; ++it) {
    if (rnorm <= tol) break;
    if (!factorize(x)) {
      st.failure = "the tangent could not be factorised";
      tangent_valid_ = false;
      return st;
    }
    ++st.factorizations;
    std::copy(K_.valuePtr(), K_.valuePtr() + K_.nonZeros(), K_values_.data());
    // Unstable (indefinite) tangent: shift it until it is positive definite,
    // which turns the Newton step into a descent direction of the energy.
    bool definite = ldlt_->info() == Eigen::Success && ldlt_->min_pivot() > 0;
    for (double shift = 1e-6; !definite && shift <= 1e3; shift *= 10) {
      definite = factorize_shifted(shift);
      ++st.factorizations;
    }
    tangent_valid_ = false;
    if (!definite) {
      st.failure = "no positive definite shift of the tangent was found";
      return st;
    }
    dx_ = ldlt_->solve(r_);
    dx_ = -dx_;
    const double slope = r_.dot(dx_);  // directional derivative of the potential (< 0)
    double alpha = 1.0, trial = std::numeric_limits<double>::infinity();
    bool accepted = false;
    for (int ls = 0; ls < 40; ++ls, alpha *= 0.5) {
      x_trial_ = x;
      for (int g = 0; g < 3 * node_count_; ++g)
        if (const int d = dof_[g]; d >= 0) x_trial_[g] += alpha * dx_[d];
      const double pi_trial = potential(x_trial_, f_ext);
      if (!std::isfinite(pi_trial)) continue;  // an element would invert: shorter step
      const bool armijo = pi_trial <= pi + 1e-4 * alpha * slope;
      // Near equilibrium the energy decrease drowns in round-off: then a
      // smaller residual decides.
      const bool flat = std::abs(pi_trial - pi) <= 1e-12 * std::max(std::abs(pi), 1e-300) + 1e-300;
      if (!armijo && !flat) continue;
      trial = residual(x_trial_, f_ext, r_trial_);
      if (armijo || trial < rnorm) {
        accepted = true;
        pi = pi_trial;
        break;
      }
    }
    if (!accepted) {
      st.failure = "the line search found no lower energy along the Newton direction";
      break;
    }
    x.swap(x_trial_);
    r_.swap(r_trial_);
    rnorm = trial;
    ++st.iterations;
    st.residual = rnorm;
  }
  st.conclude(rnorm, tol);
  return st;
}

}  // namespace softservo::sim
