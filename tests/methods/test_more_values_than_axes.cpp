// Tasks with more feature values than robot axes: an m × n Â, m > n
// (docs/methods.md, "More feature values than robot axes"). On the linear
// plant η = A x + η₀ with A m × n of full column rank:
//   * every online estimator recovers A, and the test motions of the
//     initialisation phase move each of the n axes and give A's n columns;
//   * `fixed`, `least_squares` and an `initial` matrix take m rows of n;
//   * every law drives a reachable target to it, and an unreachable one to
//     the least-squares point, with H never increasing; the velocity limit
//     has n entries; a rank-deficient Â gives a finite u.
#include "controllers/hirai_wada_controller.hpp"
#include "controllers/ibvs_controller.hpp"
#include "controllers/passivity_controllers.hpp"
#include "estimators/broyden_estimator.hpp"
#include "estimators/ensemble_estimator.hpp"
#include "estimators/fixed_estimator.hpp"
#include "estimators/least_squares_estimator.hpp"
#include "estimators/rls_estimator.hpp"
#include "estimators/sliding_window_estimator.hpp"
#include "linear_plant.hpp"
#include "method_context.hpp"

#include <doctest/doctest.h>

#include <Eigen/SVD>

#include <memory>
#include <random>

using namespace softservo;
using softservo::testing::LinearPlant;
using softservo::testing::random_tall_jacobian;

namespace {

constexpr double kDt = 0.004;
// (m, n): one value per axis up to three values per axis, and m = n.
const std::vector<std::pair<int, int>> kShapes{{3, 1}, {4, 2}, {6, 2}, {5, 3}, {3, 3}};

Context context(const std::vector<ParamSpec>& specs, int m, int n, const std::map<std::string, Value>& set = {}) {
  Context ctx = softservo::testing::method_context(specs, set, m, 0, kDt);
  ctx.robot_dim = n;
  return ctx;
}

double rel_error(const Matrix& Ahat, const Matrix& A) { return (Ahat - A).norm() / A.norm(); }

std::unique_ptr<Estimator> make_estimator(const std::string& kind, int m, int n,
                                          const std::map<std::string, Value>& set = {}) {
  using namespace softservo::estimators;
  if (kind == "rls") return std::make_unique<RlsEstimator>(context(RlsEstimator::params(), m, n, set));
  if (kind == "sliding_window")
    return std::make_unique<SlidingWindowEstimator>(context(SlidingWindowEstimator::params(), m, n, set));
  if (kind == "ensemble") return std::make_unique<EnsembleEstimator>(context(EnsembleEstimator::params(), m, n, set));
  return std::make_unique<BroydenEstimator>(context(BroydenEstimator::params(), m, n, set));
}

// Random, persistently exciting steps of the n axes.
void drive(Estimator& est, const Matrix& A, int cycles) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1e-3);
  const auto n = A.cols();
  Vector x = Vector::Zero(n), dx(n);
  for (int k = 0; k < cycles; ++k) {
    for (Eigen::Index i = 0; i < n; ++i) dx(i) = g(rng);
    x += dx;
    est.update(EstimatorInput{k * kDt, kDt, A * x, x, A * dx, dx});
  }
}

std::unique_ptr<Controller> make_law(const std::string& kind, int m, int n,
                                     const std::map<std::string, Value>& set = {}) {
  using namespace softservo::controllers;
  if (kind == "ibvs") return std::make_unique<IbvsController>(context(IbvsController::params(), m, n, set));
  if (kind == "passivity")
    return std::make_unique<PassivityController>(context(PassivityController::params(), m, n, set));
  return std::make_unique<RobustPassivityController>(context(RobustPassivityController::params(), m, n, set));
}

struct LoopEnd {
  Vector err;
  double worst_increase = -1e300;  // of H between two cycles
  double H0 = 0.0;
  double biggest_u = 0.0;
};

// The law on the plant with the exact Â for `seconds`.
LoopEnd run_loop(Controller& law, LinearPlant& plant, const Vector& target, double seconds) {
  const auto m = plant.A.rows(), n = plant.A.cols();
  law.reset(static_cast<int>(m));
  ControlOutput out(static_cast<int>(m), static_cast<int>(n));
  LoopEnd end;
  double H_prev = 0.0;
  for (int k = 0; k * kDt < seconds; ++k) {
    const Vector eta = plant.eta();
    end.err = eta - target;
    law.update(ControlInput{k * kDt, kDt, end.err, eta, plant.x, plant.A}, out);
    REQUIRE(out.u.size() == n);
    REQUIRE(out.p.size() == m);
    REQUIRE(out.u.allFinite());
    if (k == 0) end.H0 = out.energy;
    if (k > 0) end.worst_increase = std::max(end.worst_increase, out.energy - H_prev);
    H_prev = out.energy;
    end.biggest_u = std::max(end.biggest_u, out.u.cwiseAbs().maxCoeff());
    plant.step(out.u, kDt);
  }
  return end;
}

}  // namespace

TEST_CASE("m > n: broyden, rls, sliding_window and ensemble recover an m × n A") {
  for (const std::string kind : {"broyden", "rls", "sliding_window", "ensemble"}) {
    for (const auto& [m, n] : kShapes) {
      CAPTURE(kind);
      CAPTURE(m);
      CAPTURE(n);
      const Matrix A = random_tall_jacobian(m, n, 500 + 10 * m + n);
      std::map<std::string, Value> set;
      if (kind == "broyden") set["gain"] = 0.5;
      auto est = make_estimator(kind, m, n, set);
      est->reset(Vector::Zero(m), Vector::Zero(n));
      REQUIRE(est->jacobian().rows() == m);
      REQUIRE(est->jacobian().cols() == n);
      CHECK(rel_error(est->jacobian(), A) > 0.2);
      drive(*est, A, 3000);
      CHECK(rel_error(est->jacobian(), A) < 1e-6);
    }
  }
}

TEST_CASE("m > n: the test motions move each of the n axes and give A's n columns") {
  for (const auto& [m, n] : kShapes) {
    CAPTURE(m);
    CAPTURE(n);
    const Matrix A = random_tall_jacobian(m, n, 700 + 10 * m + n);
    auto est =
        make_estimator("broyden", m, n, {{"explore", std::string("test_motions")}, {"test_step", Doubles{0.01}}});
    LinearPlant plant(A, Vector::Zero(m));
    est->reset(plant.eta(), plant.x);
    Vector u = Vector::Zero(n), x_prev = plant.x, eta_prev = plant.eta();
    std::vector<double> reach(static_cast<std::size_t>(n), 0.0);
    int k = 0;
    for (; k < 20000 && est->exploring(u); ++k) {
      plant.step(u, kDt);
      for (int j = 0; j < n; ++j) reach[static_cast<std::size_t>(j)] = std::max(reach[j], std::abs(plant.x(j)));
      const Vector eta = plant.eta();
      est->update(EstimatorInput{(k + 1) * kDt, kDt, eta, plant.x, eta - eta_prev, plant.x - x_prev});
      x_prev = plant.x;
      eta_prev = eta;
    }
    CHECK_FALSE(est->exploring(u));
    for (int j = 0; j < n; ++j) CHECK(reach[static_cast<std::size_t>(j)] >= 0.0099);  // every axis moved
    CHECK(rel_error(est->jacobian(), A) < 1e-6);
  }
}

TEST_CASE("m > n: fixed, least_squares and a given initial matrix take m rows of n, and refuse another shape") {
  using namespace softservo::estimators;
  const Rows rows{{1, 2}, {3, 4}, {5, 6}};
  FixedEstimator fixed(context(FixedEstimator::params(), 3, 2, {{"matrix", rows}}));
  CHECK(fixed.jacobian() == (Matrix(3, 2) << 1, 2, 3, 4, 5, 6).finished());
  CHECK_THROWS_AS(FixedEstimator(context(FixedEstimator::params(), 3, 3, {{"matrix", rows}})), ConfigError);
  CHECK_THROWS_AS(FixedEstimator(context(FixedEstimator::params(), 2, 2, {{"matrix", rows}})), ConfigError);

  BroydenEstimator given(
      context(BroydenEstimator::params(), 3, 2, {{"initial", std::string("given")}, {"matrix", rows}}));
  given.reset(Vector::Zero(3), Vector::Zero(2));
  CHECK(given.jacobian() == fixed.jacobian());
  CHECK_THROWS_AS(BroydenEstimator(
                      context(BroydenEstimator::params(), 3, 1, {{"initial", std::string("given")}, {"matrix", rows}})),
                  ConfigError);

  // η_i = b_i0 + b_i1 x_0 + b_i2 x_1: linear, so Â is the slopes.
  const Rows degrees{{1, 1}, {1, 1}, {1, 1}};
  LeastSquaresEstimator ls(context(LeastSquaresEstimator::params(), 3, 2,
                                   {{"degrees", degrees}, {"parameters", Doubles{0, 1, 2, 0, 3, 4, 0, 5, 6}}}));
  ls.reset(Vector::Zero(3), Vector::Zero(2));
  CHECK(ls.jacobian() == fixed.jacobian());
  CHECK_THROWS_AS(
      LeastSquaresEstimator(context(LeastSquaresEstimator::params(), 3, 1,
                                    {{"degrees", degrees}, {"parameters", Doubles{0, 1, 2, 0, 3, 4, 0, 5, 6}}})),
      ConfigError);
}

TEST_CASE("m > n: every law drives a reachable target there, H never increasing") {
  for (const std::string kind : {"passivity", "robust_passivity", "ibvs"}) {
    for (const auto& [m, n] : kShapes) {
      CAPTURE(kind);
      CAPTURE(m);
      CAPTURE(n);
      const Matrix A = random_tall_jacobian(m, n, 900 + 10 * m + n);
      LinearPlant plant(A, Vector::Constant(m, 1.0));
      Vector x_star(n);
      for (int j = 0; j < n; ++j) x_star(j) = 8.0 - 5.0 * j;
      const Vector target = A * x_star + plant.eta0;
      auto law = make_law(kind, m, n);
      const LoopEnd end = run_loop(*law, plant, target, 40.0);
      CHECK(end.err.cwiseAbs().maxCoeff() < 1e-3);
      CHECK((plant.x - x_star).norm() < 1e-3);
      CHECK(end.worst_increase <= 1e-9 * end.H0);
    }
  }
}

TEST_CASE("m > n: an unreachable target ends at the least-squares point, H never increasing") {
  for (const std::string kind : {"passivity", "robust_passivity", "ibvs"}) {
    for (const auto& [m, n] : kShapes) {
      if (m == n) continue;  // every target is reachable
      CAPTURE(kind);
      CAPTURE(m);
      CAPTURE(n);
      const Matrix A = random_tall_jacobian(m, n, 1100 + 10 * m + n);
      LinearPlant plant(A, Vector::Zero(m));
      Vector x_star(n);
      for (int j = 0; j < n; ++j) x_star(j) = -6.0 + 4.0 * j;
      // A residual orthogonal to range(A), small enough that the saturation
      // is inactive there: the least-squares point is x*, Δη the residual.
      const Eigen::JacobiSVD<Matrix> svd(A, Eigen::ComputeFullU);
      const Vector residual = 1.5 * svd.matrixU().col(m - 1);
      const Vector target = A * x_star + residual;
      auto law = make_law(kind, m, n);
      const LoopEnd end = run_loop(*law, plant, target, 40.0);
      CHECK((plant.x - x_star).norm() < 1e-3);
      CHECK((end.err + residual).norm() < 1e-3);  // Δη = A x − η* → −residual
      CHECK((A.transpose() * end.err).norm() < 1e-3);
      CHECK(end.worst_increase <= 1e-9 * end.H0);
    }
  }
}

TEST_CASE("m > n: the velocity limit has n entries, and a rank-deficient Â gives a finite u") {
  for (const std::string kind : {"passivity", "robust_passivity", "ibvs"}) {
    CAPTURE(kind);
    const int m = 4, n = 2;
    auto law = make_law(kind, m, n, {{"max_velocity", Doubles{0.5, 0.2}}});
    LinearPlant plant(random_tall_jacobian(m, n, 1301), Vector::Zero(m));
    const LoopEnd end = run_loop(*law, plant, Vector::Constant(m, 100.0), 3.0);
    CHECK(end.biggest_u <= 0.5 + 1e-12);
    CHECK_THROWS_AS(make_law(kind, m, n, {{"max_velocity", Doubles{0.5, 0.2, 0.1, 0.1}}}), ConfigError);

    auto law2 = make_law(kind, m, n);
    law2->reset(m);
    ControlOutput out(m, n);
    Matrix twins(m, n);
    twins.col(0) << 1, 2, 3, 4;
    twins.col(1) = twins.col(0);  // two axes that move η alike
    const Vector err = (Vector(m) << 10, -3, 4, 1).finished(), eta = Vector::Zero(m), x = Vector::Zero(n);
    law2->update(ControlInput{0.0, kDt, err, eta, x, twins}, out);
    CHECK(out.near_singular);
    CHECK(out.u.allFinite());
    law2->update(ControlInput{kDt, kDt, err, eta, x, Matrix::Zero(m, n)}, out);
    CHECK(out.u.isZero());
  }
}

TEST_CASE("m > n: hirai_wada positions more nodes than it grasps by its model's pseudo-inverse") {
  using namespace softservo::controllers;
  // one grasped node (n = 2), two positioned (m = 4)
  const Context ctx =
      context(HiraiWadaController::params(), 4, 2, {{"grasped_nodes", Ints{7}}, {"positioned_nodes", Ints{4, 5}}});
  HiraiWadaController law(ctx);
  law.reset(4);
  ControlOutput out(4, 2);
  const Vector err = (Vector(4) << 10, -3, 4, 1).finished();
  law.update(ControlInput{0.0, kDt, err, Vector::Zero(4), Vector::Zero(2), Matrix::Zero(4, 2)}, out);
  CHECK(out.u.size() == 2);
  CHECK(out.u.allFinite());
  CHECK(out.u.norm() > 0.0);
  // 2 × grasped must be n
  CHECK_THROWS_AS(HiraiWadaController(context(HiraiWadaController::params(), 4, 2,
                                              {{"grasped_nodes", Ints{7, 6}}, {"positioned_nodes", Ints{4, 5}}})),
                  ConfigError);
}
