// Closed loops on a linear plant with the exact Â: the energy H (13) never
// increases and Δη → 0 for `passivity` (eq. 14); `robust_passivity` stays
// bounded under a bounded disturbance d (16) and returns when d stops
// (Proposition 1, ISS). Plus the shared pieces: the potential (29) and its
// energy, the velocity limit, the robust inverse.
#include "controllers/passivity_controllers.hpp"
#include "controllers/saturated_potential.hpp"
#include "linear_plant.hpp"
#include "method_context.hpp"

#include <doctest/doctest.h>

#include <functional>

using namespace softservo;
using namespace softservo::controllers;
using softservo::testing::LinearPlant;
using softservo::testing::method_context;
using softservo::testing::random_jacobian;

namespace {

constexpr double kDt = 0.004;

struct Trace {
  std::vector<double> t, H, error_norm;
  std::vector<Vector> u;
  bool near_singular_seen = false;
};

// Runs controller `law` on the plant for `seconds`, with Â = the plant's A
// (or `jacobian` when given) and an optional disturbance d(t).
Trace run_loop(Controller& law, LinearPlant& plant, const Vector& target, double seconds,
               const std::function<Vector(double)>& d = nullptr, const Matrix* jacobian = nullptr) {
  const int m = static_cast<int>(target.size());
  law.reset(m);
  ControlOutput out(m);
  Trace tr;
  const Matrix& Ahat = jacobian ? *jacobian : plant.A;
  for (int k = 0; k * kDt < seconds; ++k) {
    const double t = k * kDt;
    const Vector eta = plant.eta();
    const Vector err = eta - target;
    law.update(ControlInput{t, kDt, err, eta, plant.x, Ahat}, out);
    REQUIRE(out.u.allFinite());
    tr.t.push_back(t);
    tr.H.push_back(out.energy);
    tr.error_norm.push_back(err.norm());
    tr.u.push_back(out.u);
    tr.near_singular_seen |= out.near_singular;
    if (d) {
      const Vector dist = d(t);
      plant.step(out.u, kDt, &dist);
    } else {
      plant.step(out.u, kDt);
    }
  }
  return tr;
}

double max_increase(const std::vector<double>& H) {
  double worst = -1e300;
  for (std::size_t k = 1; k < H.size(); ++k) worst = std::max(worst, H[k] - H[k - 1]);
  return worst;
}

}  // namespace

TEST_CASE("saturated potential (29): gradient, and U integrated through the saturation") {
  SaturatedPotential U(3.0, Vector::Constant(2, 20.0));
  Vector g(2);
  const Vector e = (Vector(2) << 1.0, -10.0).finished();
  U.gradient(e, g);
  CHECK(g(0) == doctest::Approx(3.0));
  CHECK(g(1) == doctest::Approx(-20.0));
  // ½·3·1² + (20·10 − 20²/(2·3))
  CHECK(U.energy(e) == doctest::Approx(1.5 + 200.0 - 400.0 / 6.0));
  // C¹ at the saturation point and ∂U/∂η = gradient everywhere
  for (double x : {-30.0, -6.7, -6.0, 0.3, 6.66, 6.7, 50.0}) {
    const double h = 1e-6;
    const Vector a = (Vector(2) << x + h, 0.0).finished(), b = (Vector(2) << x - h, 0.0).finished();
    const Vector c = (Vector(2) << x, 0.0).finished();
    U.gradient(c, g);
    CHECK((U.energy(a) - U.energy(b)) / (2 * h) == doctest::Approx(g(0)).epsilon(1e-6));
  }
}

TEST_CASE("passivity with the exact Â: H never increases (14) and Δη → 0") {
  for (int m : {2, 3, 4, 6}) {
    CAPTURE(m);
    LinearPlant plant(200.0 * random_jacobian(m, 50 + m), Vector::Constant(m, 300.0));
    Vector target = plant.eta();
    for (int i = 0; i < m; ++i) target(i) += (i % 2 ? -1.0 : 1.0) * (30.0 + 10.0 * i);  // saturated at start
    PassivityController law(method_context(PassivityController::params(), {}, m));
    const Trace tr = run_loop(law, plant, target, 60.0);
    CHECK(max_increase(tr.H) <= 1e-12 * tr.H.front());
    CHECK(tr.H.back() < 1e-6 * tr.H.front());
    CHECK(tr.error_norm.back() < 1e-3 * tr.error_norm.front());
    CHECK_FALSE(tr.near_singular_seen);
  }
}

TEST_CASE("robust_passivity with the exact Â also dissipates H and converges") {
  const int m = 3;
  LinearPlant plant(50.0 * random_jacobian(m, 77), Vector::Zero(m));
  const Vector target = (Vector(m) << 40.0, -25.0, 5.0).finished();
  RobustPassivityController law(method_context(RobustPassivityController::params(), {}, m));
  const Trace tr = run_loop(law, plant, target, 60.0);
  CHECK(max_increase(tr.H) <= 1e-12 * tr.H.front());
  CHECK(tr.error_norm.back() < 1e-3 * tr.error_norm.front());
}

TEST_CASE("robust_passivity is ISS: bounded Δη under a bounded d (16), back to the target when d stops") {
  const int m = 2;
  LinearPlant plant(300.0 * random_jacobian(m, 4), Vector::Constant(m, 200.0));
  const Vector target = plant.eta() + (Vector(m) << 25.0, -15.0).finished();
  // |d| ≤ 2.5 px/s, below what the saturated law can reject (r/C = 4 px/s)
  const double d_on = 20.0, d_off = 50.0;
  auto d = [&](double t) -> Vector {
    Vector v = Vector::Zero(m);
    if (t >= d_on && t < d_off) v << 2.0 * std::sin(0.7 * t), 1.5 * std::cos(0.4 * t) + 0.5;
    return v;
  };
  // and an inexact Â: 20 % gain error and a 10° rotation, part of d as well
  const double c = std::cos(0.17), s = std::sin(0.17);
  const Matrix R = (Matrix(2, 2) << c, -s, s, c).finished();
  const Matrix Ahat = 1.2 * R * plant.A;
  RobustPassivityController law(method_context(RobustPassivityController::params(), {}, m));
  const Trace tr = run_loop(law, plant, target, 90.0, d, &Ahat);
  double before = 0, during = 0, after_end = tr.error_norm.back();
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    if (tr.t[k] > d_on - 1 && tr.t[k] < d_on) before = std::max(before, tr.error_norm[k]);
    if (tr.t[k] >= d_on && tr.t[k] < d_off) during = std::max(during, tr.error_norm[k]);
  }
  MESSAGE("ISS: ‖Δη‖ before d " << before << ", max during d " << during << ", 40 s after d stops " << after_end);
  CHECK(before < 0.1);      // converged before the disturbance
  CHECK(during < 5.0);      // bounded while it acts (the gain bound of Prop. 1)
  CHECK(during > 0.1);      // ... and it did act
  CHECK(after_end < 0.05);  // back to the target once it stops
}

TEST_CASE("the laws honour max_velocity by uniform scaling, and survive a singular Â") {
  const int m = 2;
  LinearPlant plant(Matrix::Identity(m, m), Vector::Zero(m));
  const Vector target = (Vector(m) << 100.0, 40.0).finished();
  RobustPassivityController law(
      method_context(RobustPassivityController::params(), {{"max_velocity", Doubles{0.5}}}, m));
  const Trace tr = run_loop(law, plant, target, 5.0);
  double biggest = 0;
  for (const auto& u : tr.u) biggest = std::max(biggest, u.cwiseAbs().maxCoeff());
  CHECK(biggest <= 0.5 + 1e-12);
  CHECK(biggest > 0.49);  // the limit was active
  // direction kept: u ∥ (p − c∇U), which is (1, 1) while both coordinates saturate
  CHECK(tr.u[200](0) == doctest::Approx(tr.u[200](1)));

  RobustPassivityController law2(method_context(RobustPassivityController::params(), {}, m));
  law2.reset(m);
  ControlOutput out(m);
  const Matrix singular = (Matrix(2, 2) << 1.0, 2.0, 2.0, 4.0).finished();
  const Vector err = (Vector(m) << 10.0, -3.0).finished(), zero = Vector::Zero(m);
  law2.update(ControlInput{0.0, kDt, err, zero, zero, singular}, out);
  CHECK(out.near_singular);
  CHECK(out.u.allFinite());
  // numerically zero: an "exact" inverse would command ~1e300
  law2.update(ControlInput{kDt, kDt, err, zero, zero, 1e-300 * Matrix::Identity(2, 2)}, out);
  CHECK(out.near_singular);
  CHECK(out.u.isZero());
  const Matrix nan_matrix = Matrix::Constant(2, 2, std::nan(""));
  law2.update(ControlInput{kDt, kDt, err, zero, zero, nan_matrix}, out);
  CHECK(out.u.isZero());
  CHECK(std::isfinite(out.energy));
}

TEST_CASE("passivity-law parameters are checked against m") {
  CHECK_THROWS_AS(RobustPassivityController(
                      method_context(RobustPassivityController::params(), {{"limit", Doubles{20.0, 20.0, 20.0}}}, 2)),
                  ConfigError);
  CHECK_NOTHROW(RobustPassivityController(
      method_context(RobustPassivityController::params(), {{"damping", Doubles{5.0, 2.0}}}, 2)));
}
