// least_squares (eqs. 5–8): recovers eq. (30)'s b exactly from noise-free
// data, survives a singular regressor through Tikhonov, Â = ∂(W b̂)/∂x, and
// the identify file round trip, and the estimator's own identification
// (softservo::Identifiable) on eq. (30).
#include "estimators/identification_motion.hpp"
#include "estimators/least_squares_estimator.hpp"
#include "estimators/least_squares_fit.hpp"
#include "estimators/parameter_file.hpp"
#include "method_context.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

using namespace softservo;
using namespace softservo::estimators;
using softservo::testing::method_context;

namespace {

const std::vector<std::vector<int>> kEq30 = {{3, 2}, {2, 3}};

// b of eq. (30): b0..b11
Vector eq30_b() {
  Vector b(12);
  b << 320.0, 850.0, -120.0, 35.0, 40.0, -15.0,  //
      240.0, -30.0, 12.0, 910.0, 60.0, -22.0;
  return b;
}

// eq. (30) written out by hand, to check the regressor's ordering
Vector eq30(const Vector& b, const Vector& x) {
  const double x1 = x(0), x2 = x(1);
  Vector eta(2);
  eta(0) = b(0) + b(1) * x1 + b(2) * x1 * x1 + b(3) * x1 * x1 * x1 + b(4) * x2 + b(5) * x2 * x2;
  eta(1) = b(6) + b(7) * x1 + b(8) * x1 * x1 + b(9) * x2 + b(10) * x2 * x2 + b(11) * x2 * x2 * x2;
  return eta;
}

IdentificationData lissajous_data(const Vector& b, int samples, double amplitude) {
  IdentificationMotion motion(Vector::Constant(2, amplitude), 0.1);
  IdentificationData data;
  Vector dx(2);
  for (int k = 0; k < samples; ++k) {
    motion.displacement(k * 0.004 * 10, dx);
    data.add(dx, eq30(b, dx));
  }
  return data;
}

}  // namespace

TEST_CASE("the regressor is eq. (30) in the paper's parameter order, and its Jacobian is ∂(W b)/∂x") {
  const PolynomialRegressor W(kEq30);
  CHECK(W.parameter_count() == 12);
  const Vector b = eq30_b(), x = (Vector(2) << 0.3, -0.7).finished();
  Vector eta(2);
  W.predict(x, b, eta);
  CHECK((eta - eq30(b, x)).norm() < 1e-12);
  Matrix Wx(2, 12);
  W.regressor(x, Wx);
  CHECK((Wx * b - eta).norm() < 1e-12);
  Matrix A(2, 2);
  W.jacobian(x, b, A);
  const double h = 1e-6;
  for (int j = 0; j < 2; ++j) {
    Vector xp = x, xm = x;
    xp(j) += h;
    xm(j) -= h;
    const Vector fd = (eq30(b, xp) - eq30(b, xm)) / (2 * h);
    CHECK((fd - A.col(j)).norm() < 1e-6 * A.norm());
  }
}

TEST_CASE("least squares recovers eq. (30)'s b to 1e-9 from noise-free testing deformations") {
  const Vector b = eq30_b();
  const IdentificationData data = lissajous_data(b, 2000, 0.8);
  const FitResult fit = fit_least_squares(PolynomialRegressor(kEq30), data);
  CHECK_FALSE(fit.regularised);
  CHECK(fit.samples == 2000);
  MESSAGE("eq. 30 fit: max |b̂ − b| = " << (fit.b - b).cwiseAbs().maxCoeff() << ", cond " << fit.condition);
  CHECK((fit.b - b).cwiseAbs().maxCoeff() < 1e-9);
  CHECK(fit.residual_rms < 1e-9);
}

TEST_CASE("least squares survives a singular regressor through Tikhonov") {
  const Vector b = eq30_b();
  // x2 never moves: its monomials are collinear with the constant, W⃗ᵀW⃗ singular
  IdentificationData data;
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int k = 0; k < 300; ++k) {
    const Vector x = (Vector(2) << u(rng), 0.25).finished();
    data.add(x, eq30(b, x));
  }
  const PolynomialRegressor W(kEq30);
  const FitResult fit = fit_least_squares(W, data);
  CHECK(fit.regularised);
  CHECK(std::isinf(fit.condition));
  CHECK(fit.b.allFinite());
  CHECK(fit.b.norm() < 10 * b.norm());  // minimum-norm-like, not blown up
  CHECK(fit.residual_rms < 1e-6);       // still explains the data it saw
  // the identifiable part is right: the x1 derivatives at a sampled point
  Matrix A_fit(2, 2), A_true(2, 2);
  const Vector x = (Vector(2) << 0.1, 0.25).finished();
  W.jacobian(x, fit.b, A_fit);
  W.jacobian(x, b, A_true);
  CHECK(std::fabs(A_fit(0, 0) - A_true(0, 0)) < 1e-6 * std::fabs(A_true(0, 0)));
  CHECK(std::fabs(A_fit(1, 0) - A_true(1, 0)) < 1e-6 * std::fabs(A_true(1, 0)) + 1e-6);

  // fewer samples than parameters: singular too, no crash
  IdentificationData tiny;
  tiny.add(Vector::Zero(2), eq30(b, Vector::Zero(2)));
  const FitResult tiny_fit = fit_least_squares(W, tiny);
  CHECK(tiny_fit.regularised);
  CHECK(tiny_fit.b.allFinite());
  CHECK_THROWS_AS(fit_least_squares(W, IdentificationData{}), Error);
}

TEST_CASE("least_squares estimator: Â = ∂(W b̂)/∂x at the current x, from inline b̂ or an identify file") {
  const Vector b = eq30_b();
  Doubles inline_b(b.data(), b.data() + b.size());
  const Rows degrees{{3, 2}, {2, 3}};
  LeastSquaresEstimator est(
      method_context(LeastSquaresEstimator::params(), {{"degrees", degrees}, {"parameters", inline_b}}, 2));
  const Vector x = (Vector(2) << 0.2, -0.1).finished(), zero = Vector::Zero(2);
  est.reset(zero, zero);
  est.update(EstimatorInput{0.0, 0.004, eq30(b, x), x, zero, zero});
  Matrix expected(2, 2);
  PolynomialRegressor(kEq30).jacobian(x, b, expected);
  CHECK((est.jacobian() - expected).norm() < 1e-12);

  // what `softservo identify` does: fit, write; then the estimator loads the file
  const auto dir = std::filesystem::temp_directory_path() / "softservo_methods_ls";
  std::filesystem::create_directories(dir);
  const FitResult fit = fit_least_squares(PolynomialRegressor(kEq30), lissajous_data(b, 500, 0.5));
  write_parameter_file((dir / "b.toml").string(), PolynomialRegressor(kEq30), fit);
  auto ctx =
      method_context(LeastSquaresEstimator::params(), {{"degrees", degrees}, {"file", std::string("b.toml")}}, 2);
  ctx.base_dir = dir.string();
  LeastSquaresEstimator from_file(ctx);
  CHECK((from_file.parameters() - b).cwiseAbs().maxCoeff() < 1e-9);

  SUBCASE("a file for other degrees, a missing file, both sources or none are config errors") {
    auto other = method_context(LeastSquaresEstimator::params(),
                                {{"degrees", Rows{{1, 1}, {1, 1}}}, {"file", std::string("b.toml")}}, 2);
    other.base_dir = dir.string();
    CHECK_THROWS_AS(LeastSquaresEstimator{other}, ConfigError);
    auto missing =
        method_context(LeastSquaresEstimator::params(), {{"degrees", degrees}, {"file", std::string("nope.toml")}}, 2);
    missing.base_dir = dir.string();
    CHECK_THROWS_AS(LeastSquaresEstimator{missing}, ConfigError);
    CHECK_THROWS_AS(LeastSquaresEstimator(method_context(LeastSquaresEstimator::params(), {{"degrees", degrees}}, 2)),
                    ConfigError);
    CHECK_THROWS_AS(LeastSquaresEstimator(method_context(LeastSquaresEstimator::params(),
                                                         {{"degrees", degrees}, {"parameters", Doubles{1, 2}}}, 2)),
                    ConfigError);
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE(
    "least_squares identifies itself: built to be identified it needs no b̂, commands the testing motion, "
    "records and writes a file it then loads") {
  const Vector b = eq30_b();
  const Rows degrees{{3, 2}, {2, 3}};
  const auto dir = std::filesystem::temp_directory_path() / "softservo_methods_ls_identify";
  std::filesystem::create_directories(dir);
  const auto file = dir / "identified.toml";
  std::filesystem::remove(file);
  auto ctx = method_context(LeastSquaresEstimator::params(),
                            {{"degrees", degrees},
                             {"file", std::string("identified.toml")},
                             {"identify_amplitude", Doubles{0.5}},
                             {"identify_duration", 20.0}},
                            2);
  ctx.base_dir = dir.string();
  CHECK_THROWS_AS(LeastSquaresEstimator{ctx}, ConfigError);  // to run, the file must exist
  ctx.identifying = true;
  LeastSquaresEstimator est(ctx);
  Identifiable& identifiable = est;
  Vector u = Vector::Zero(2);
  CHECK_FALSE(est.exploring(u));  // not before begin_identification()
  CHECK(identifiable.begin_identification() == doctest::Approx(20.0));

  // the loop: x integrates the commanded velocity, η = eq. (30) at x
  const double dt = ctx.period;
  Vector x = Vector::Zero(2), x_prev = x;
  est.reset(eq30(b, x), x);
  CHECK(est.jacobian().isIdentity());
  double box = 0.0;
  for (int k = 1; k <= 5000; ++k) {
    REQUIRE(est.exploring(u));
    x_prev = x;
    x += dt * u;
    box = std::max(box, x.cwiseAbs().maxCoeff());
    est.update(EstimatorInput{k * dt, dt, eq30(b, x), x, eq30(b, x) - eq30(b, x_prev), x - x_prev});
  }
  CHECK(box > 0.4);    // the motion visits the box ...
  CHECK(box < 0.505);  // ... and stays in it (forward Euler drifts by up to a·ω·δt = 0.002)
  const std::string line = identifiable.finish_identification(file.string());
  CHECK(line.find("identified 12 parameters from 5001 samples (full rank") == 0);
  ctx.identifying = false;
  LeastSquaresEstimator loaded(ctx);
  CHECK((loaded.parameters() - b).cwiseAbs().maxCoeff() < 1e-6 * b.cwiseAbs().maxCoeff());
  CHECK_THROWS_AS(identifiable.finish_identification((dir / "no" / "such" / "dir.toml").string()), Error);
  std::filesystem::remove_all(dir);
}

TEST_CASE("identification motion stays in the box around the start and its velocity integrates to it") {
  const Vector a = (Vector(3) << 0.01, 0.02, 0.005).finished();
  IdentificationMotion motion(a, 0.1);
  Vector x = Vector::Zero(3), u(3), d(3);
  const double dt = 0.001;
  for (int k = 0; k < 40000; ++k) {
    motion.velocity((k + 0.5) * dt, u);  // midpoint rule
    x += dt * u;
    REQUIRE((x.cwiseAbs().array() <= a.array() * 1.0001).all());
  }
  motion.displacement(40000 * dt, d);
  CHECK((x - d).norm() < 1e-8);
}
