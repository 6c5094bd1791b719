// RobustSolver's two paths. The LU fast path may be taken only where the
// damped SVD would not have damped, and there both must give the same u (to
// rounding) and the same near-singular flag; everywhere else the SVD runs.
// Checked on random Â of prescribed condition number, for m = 1 … 8 and for
// non-default max_condition.
#include <softservo/linalg.hpp>

#include <doctest/doctest.h>

#include <Eigen/QR>
#include <Eigen/SVD>

#include <cmath>
#include <limits>
#include <random>

using namespace softservo;
using Path = RobustSolver::Path;

namespace {

constexpr int kSizes[] = {1, 2, 3, 4, 6, 8};

Matrix random_orthogonal(int m, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const Matrix G = Matrix::NullaryExpr(m, m, [&] { return n(rng); });
  return Eigen::HouseholderQR<Matrix>(G).householderQ();
}

// U·diag(σ)·Vᵀ with σ from `scale` down to scale/cond (log-spaced), U, V random.
Matrix with_condition(int m, double cond, std::mt19937_64& rng, double scale = 1.0) {
  Vector sigma(m);
  for (int i = 0; i < m; ++i) sigma(i) = scale * std::pow(cond, m == 1 ? 0.0 : -double(i) / (m - 1));
  return random_orthogonal(m, rng) * sigma.asDiagonal() * random_orthogonal(m, rng).transpose();
}

double log_uniform(double lo, double hi, std::mt19937_64& rng) {
  return std::exp(std::uniform_real_distribution<double>(std::log(lo), std::log(hi))(rng));
}

double cond2(const Matrix& A) {
  const Vector s = Eigen::JacobiSVD<Matrix>(A).singularValues();
  return s(0) / s(s.size() - 1);
}

// The same Â and y through a solver as shipped and through one forced to the SVD.
struct BothPaths {
  RobustSolver fast, svd;
  Vector u_fast, u_svd;
  bool damped_fast = false, damped_svd = false;
  BothPaths(int m, double max_condition) : fast(m, max_condition), svd(m, max_condition), u_fast(m), u_svd(m) {
    svd.set_method(RobustSolver::Method::svd);
  }
  void solve(const Matrix& A, const Vector& y) {
    damped_fast = fast.solve(A, y, u_fast);
    damped_svd = svd.solve(A, y, u_svd);
  }
  double relative_difference() const {
    return (u_fast - u_svd).norm() / std::max(u_svd.norm(), std::numeric_limits<double>::min());
  }
};

}  // namespace

TEST_CASE("on random well-conditioned Â the LU path is taken and agrees with the SVD") {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int m : kSizes) {
    for (double kappa : {1e4, 1e2, 1e8}) {
      CAPTURE(m);
      CAPTURE(kappa);
      BothPaths both(m, kappa);
      // The bound the LU path proves is at most m^⅛·cond₂, and must clear
      // min(max_condition, 1e6) by 1e-4: below this every Â must pass.
      const double sure_fast = std::min(kappa, 1e6) / std::pow(m, 1.0 / 8.0) / 1.0001 / 1.001;
      for (int trial = 0; trial < 200; ++trial) {
        const double cond = log_uniform(1.0, sure_fast, rng);
        const Matrix A = with_condition(m, cond, rng, log_uniform(1e-3, 1e3, rng));
        const Vector y = Vector::NullaryExpr(m, [&] { return 10.0 * n(rng); });
        both.solve(A, y);
        CAPTURE(cond);
        REQUIRE(both.fast.last_path() == Path::lu);
        CHECK_FALSE(both.damped_fast);
        CHECK_FALSE(both.damped_svd);
        CHECK(both.relative_difference() <= 1e-10);
        // The condition the LU path did not need is still exact when asked for.
        CHECK(both.fast.last_condition() == doctest::Approx(both.svd.last_condition()).epsilon(1e-12));
        CHECK(both.fast.last_condition() == doctest::Approx(m == 1 ? 1.0 : cond).epsilon(1e-6));
      }
    }
  }
}

TEST_CASE("near-singular Â takes the SVD path, with the SVD's u and flag") {
  std::mt19937_64 rng(11);
  const double kappa = 1e4;
  for (int m : kSizes) {
    if (m == 1) continue;  // a 1 × 1 Â has cond 1 or is zero
    CAPTURE(m);
    BothPaths both(m, kappa);
    const Vector y = Vector::LinSpaced(m, -3.0, 5.0);
    // inside the 1e-4 margin, just above max_condition, far beyond
    for (double cond : {kappa * (1 - 1e-5), kappa * 1.001, 10 * kappa, 1e12, 1e17}) {
      CAPTURE(cond);
      const Matrix A = with_condition(m, cond, rng);
      both.solve(A, y);
      CHECK(both.fast.last_path() == Path::svd);
      CHECK(both.damped_fast == both.damped_svd);
      CHECK(both.damped_fast == (cond > kappa));
      CHECK((both.u_fast - both.u_svd).cwiseAbs().maxCoeff() == 0.0);  // the same code ran
      CHECK(both.fast.last_condition() == both.svd.last_condition());
    }
    Matrix rank_deficient = with_condition(m, 10.0, rng);
    rank_deficient.col(m - 1) = rank_deficient.col(0);
    both.solve(rank_deficient, y);
    CHECK(both.fast.last_path() == Path::svd);
    CHECK(both.damped_fast);
    CHECK(both.u_fast.allFinite());
  }
}

TEST_CASE("over random Â of every condition the flag is the SVD's in every solve, and u agrees") {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int m : kSizes) {
    for (double kappa : {1e4, 50.0, 1e9}) {
      CAPTURE(m);
      CAPTURE(kappa);
      BothPaths both(m, kappa);
      int lu = 0, svd = 0;
      for (int trial = 0; trial < 500; ++trial) {
        // half from prescribed conditions around max_condition, half plain Gaussian
        const Matrix A = trial % 2 ? with_condition(m, log_uniform(1.0, 100 * kappa, rng), rng)
                                   : Matrix::NullaryExpr(m, m, [&] { return n(rng); });
        const Vector y = Vector::NullaryExpr(m, [&] { return n(rng); });
        both.solve(A, y);
        CAPTURE(cond2(A));
        REQUIRE(both.damped_fast == both.damped_svd);
        if (both.fast.last_path() == Path::lu) {
          ++lu;
          CHECK(cond2(A) <= std::min(kappa, 1e6) / 1.0001 * (1 + 1e-9));
          CHECK(both.relative_difference() <= 1e-9);
        } else {
          ++svd;
          CHECK((both.u_fast - both.u_svd).cwiseAbs().maxCoeff() == 0.0);
        }
      }
      // Both paths were exercised (else this test would prove nothing).
      CHECK(lu > 0);
      if (m > 1) CHECK(svd > 0);
    }
  }
}

TEST_CASE("the fast path needs cond₂ below max_condition by 1e-4, and below 1e6, whatever max_condition") {
  std::mt19937_64 rng(5);
  const Vector y = Vector::Ones(4);
  Vector u(4);
  // max_condition within 1e-4 of 1: no Â qualifies, not even the identity
  RobustSolver tight(4, 1.00001);
  CHECK_FALSE(tight.solve(Matrix::Identity(4, 4), y, u));
  CHECK(tight.last_path() == Path::svd);
  CHECK(u.isApprox(y));
  // a huge max_condition still leaves cond 1e7 to the SVD (which does not damp it)
  RobustSolver loose(4, 1e12);
  CHECK_FALSE(loose.solve(with_condition(4, 1e7, rng), y, u));
  CHECK(loose.last_path() == Path::svd);
  CHECK_FALSE(loose.solve(with_condition(4, 10.0, rng), y, u));
  CHECK(loose.last_path() == Path::lu);
}

TEST_CASE("Method::svd forces the SVD; non-finite and zero Â give u = 0, flagged") {
  const int m = 3;
  RobustSolver solver(m);
  Vector u(m);
  const Vector y = Vector::Ones(m);
  solver.set_method(RobustSolver::Method::svd);
  CHECK_FALSE(solver.solve(Matrix::Identity(m, m), y, u));
  CHECK(solver.last_path() == Path::svd);
  solver.set_method(RobustSolver::Method::automatic);
  CHECK_FALSE(solver.solve(Matrix::Identity(m, m), y, u));
  CHECK(solver.last_path() == Path::lu);
  CHECK(solver.last_condition() == doctest::Approx(1.0));

  CHECK(solver.solve(Matrix::Zero(m, m), y, u));
  CHECK(solver.last_path() == Path::svd);
  CHECK(u.isZero(0.0));
  CHECK(solver.last_condition() == std::numeric_limits<double>::infinity());
  Matrix nan_matrix = Matrix::Identity(m, m);
  nan_matrix(1, 2) = std::nan("");
  CHECK(solver.solve(nan_matrix, y, u));
  CHECK(solver.last_path() == Path::none);
  CHECK(u.isZero(0.0));
  CHECK(solver.solve(Matrix::Identity(m, m), Vector::Constant(m, INFINITY), u));
  CHECK(u.isZero(0.0));
  // 1e-300·I is perfectly conditioned, but its inverse overflows: the SVD path zeroes u
  CHECK(solver.solve(1e-300 * Matrix::Identity(m, m), Vector::Constant(m, 1e10), u));
  CHECK(u.isZero(0.0));
}
