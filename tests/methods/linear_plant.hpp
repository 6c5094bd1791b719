// A test plant for the estimator and control-law checks: η = A x + η₀ with
// an optional flow disturbance, the paper's (4)/(16) with a constant A,
// integrated with the loop period (ẋ = u held over δt).
#pragma once

#include <softservo/types.hpp>

#include <Eigen/QR>

#include <random>

namespace softservo::testing {

struct LinearPlant {
  Matrix A;
  Vector eta0;
  Vector x;
  Vector d_integral;  // ∫ d dt: the disturbance's contribution to η

  LinearPlant(Matrix A_, Vector eta0_)
      : A(std::move(A_)), eta0(std::move(eta0_)), x(Vector::Zero(A.cols())), d_integral(Vector::Zero(A.rows())) {}

  Vector eta() const { return A * x + eta0 + d_integral; }
  // η̇ = A u + d over one period
  void step(const Vector& u, double dt, const Vector* d = nullptr) {
    x += dt * u;
    if (d) d_integral += dt * *d;
  }
};

// A random matrix with singular values in [lo, hi]: well conditioned, so a
// test failure is the method's, not the plant's.
inline Matrix random_jacobian(int m, std::uint64_t seed, double lo = 0.5, double hi = 2.0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> s(lo, hi);
  Matrix G(m, m), H(m, m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      G(i, j) = n(rng);
      H(i, j) = n(rng);
    }
  Eigen::HouseholderQR<Matrix> qg(G), qh(H);
  Matrix Q1 = qg.householderQ(), Q2 = qh.householderQ();
  Vector sigma(m);
  for (int i = 0; i < m; ++i) sigma(i) = s(rng);
  return Q1 * sigma.asDiagonal() * Q2.transpose();
}

// An m × n matrix (m ≥ n) with its n singular values in [lo, hi]: full
// column rank, for the tasks with more feature values than robot axes.
inline Matrix random_tall_jacobian(int m, int n, std::uint64_t seed, double lo = 0.5, double hi = 2.0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> s(lo, hi);
  Matrix G(m, n), H(n, n);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) G(i, j) = g(rng);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) H(i, j) = g(rng);
  Eigen::HouseholderQR<Matrix> qg(G), qh(H);
  const Matrix Q1 = qg.householderQ() * Matrix::Identity(m, n);  // thin: m × n, orthonormal columns
  const Matrix Q2 = qh.householderQ();
  Vector sigma(n);
  for (int i = 0; i < n; ++i) sigma(i) = s(rng);
  return Q1 * sigma.asDiagonal() * Q2.transpose();
}

}  // namespace softservo::testing
