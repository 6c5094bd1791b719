// The paper's Fig. 10 as a check: one point positioned by a 2-DOF robot on
// an elastic object, seen through a camera rolled by 30° about its optical
// axis. robust_passivity + broyden (initialised by local test motions, B2)
// converges along a near-straight image path; hirai_wada, whose fixed
// camera model is unrolled (HW2), takes a measurably longer curved path.
// Asserted on the image-space path length over the straight-line distance.
#include "controllers/hirai_wada_controller.hpp"
#include "controllers/ibvs_controller.hpp"
#include "controllers/lattice_model.hpp"
#include "controllers/passivity_controllers.hpp"
#include "estimators/broyden_estimator.hpp"
#include "method_context.hpp"

#include <doctest/doctest.h>

#include <Eigen/LU>

#include <cmath>

using namespace softservo;
using namespace softservo::controllers;
using namespace softservo::estimators;
using softservo::testing::method_context;

namespace {

constexpr double kDt = 0.004;
constexpr double kSpacing = 0.01;  // m, lattice cell
constexpr double kScale = 2000.0;  // px per m

// The "real" object: the same 2×2-cell topology as the model but other
// springs (stiff edges, soft diagonals: the model's 0.5 everywhere is only
// approximate), plus a mild quadratic geometric nonlinearity; the real
// camera has the given roll.
struct RolledScene {
  Matrix J_object;
  Eigen::Matrix2d S;
  Vector eta0 = (Vector(2) << 320.0, 240.0).finished();

  explicit RolledScene(double roll_deg) {
    LatticeSpec spec;
    spec.rows = spec.columns = 3;
    spec.spacing = kSpacing;
    spec.edge_stiffness = 1.0;
    spec.diagonal_stiffness = 0.35;
    spec.fixed = {0, 1, 2};
    spec.grasped = {7};
    spec.positioned = {4};
    J_object = LatticeModel(spec).jacobian();
    const double r = roll_deg * M_PI / 180.0;
    S << std::cos(r), -std::sin(r), std::sin(r), std::cos(r);
    S *= kScale;
  }
  Vector eta(const Vector& x) const {
    Vector p = J_object * x;
    p(0) += 10.0 * x(0) * x(1);  // ~10 % of the linear term at 1 cm
    p(1) += 10.0 * x(0) * x(0);
    return S * p + eta0;
  }
};

struct PathResult {
  double ratio = 0;        // path length / straight distance
  double final_error = 0;  // px
};

// Runs `law` (with Â from `estimator`, or from nothing for hirai_wada) on the
// scene from x = 0 towards η* = η(x*).
PathResult servo(const RolledScene& scene, Controller& law, BroydenEstimator* estimator, double seconds) {
  const int m = 2;
  Vector x = Vector::Zero(m), u(m);
  const Vector x_star = (Vector(m) << 0.02, -0.015).finished();
  const Vector target = scene.eta(x_star);
  Vector eta_prev = scene.eta(x), x_prev = x;
  const Matrix unused = Matrix::Identity(m, m);
  double t = 0.0;

  if (estimator) {  // the Appendix initialisation: local test motions (B2)
    estimator->reset(eta_prev, x_prev);
    for (int k = 0; k < 100000; ++k, t += kDt) {
      const Vector eta = scene.eta(x);
      estimator->update(EstimatorInput{t, kDt, eta, x, eta - eta_prev, x - x_prev});
      eta_prev = eta;
      x_prev = x;
      if (!estimator->exploring(u)) break;
      x += kDt * u;
    }
  }

  law.reset(m);
  ControlOutput out(m);
  const Vector e0 = scene.eta(x) - target;
  double length = 0.0;
  Vector e_prev = e0;
  for (int k = 0; k * kDt < seconds; ++k, t += kDt) {
    const Vector eta = scene.eta(x);
    const Vector err = eta - target;
    length += (err - e_prev).norm();
    e_prev = err;
    if (estimator) estimator->update(EstimatorInput{t, kDt, eta, x, eta - eta_prev, x - x_prev});
    eta_prev = eta;
    x_prev = x;
    law.update(ControlInput{t, kDt, err, eta, x, estimator ? estimator->jacobian() : unused}, out);
    x += kDt * out.u;
  }
  return {length / e0.norm(), (scene.eta(x) - target).norm()};
}

std::map<std::string, Value> hirai_wada_model() {
  // the fixed model: 2×2 lattice, springs 0.5, calibrated *unrolled* camera
  return {{"spacing", kSpacing}, {"camera_scale", kScale}, {"camera_roll_deg", 0.0}, {"gain", 0.5}};
}

}  // namespace

TEST_CASE("camera rolled by 30°: robust_passivity + broyden near-straight, hirai_wada longer and curved") {
  const RolledScene rolled(30.0), calibrated(0.0);

  BroydenEstimator broyden(method_context(
      BroydenEstimator::params(),
      {{"explore", std::string("test_motions")}, {"v_slow", Doubles{0.01}}, {"test_step", Doubles{0.001}}}, 2));
  // limit large: the potential stays quadratic, so the ideal path is straight
  // (a per-coordinate saturation bends any law's path the same way)
  RobustPassivityController rp(method_context(RobustPassivityController::params(), {{"limit", Doubles{1e4}}}, 2));
  const PathResult ours = servo(rolled, rp, &broyden, 60.0);

  HiraiWadaController hw2_law(method_context(HiraiWadaController::params(), hirai_wada_model(), 2));
  const PathResult hw2 = servo(rolled, hw2_law, nullptr, 60.0);
  HiraiWadaController hw1_law(method_context(HiraiWadaController::params(), hirai_wada_model(), 2));
  const PathResult hw1 = servo(calibrated, hw1_law, nullptr, 60.0);

  MESSAGE("path length / straight distance: robust_passivity+broyden (B2) "
          << ours.ratio << ", HW1 (calibrated) " << hw1.ratio << ", HW2 (rolled 30°) " << hw2.ratio);
  MESSAGE("final error px: ours " << ours.final_error << ", HW1 " << hw1.final_error << ", HW2 " << hw2.final_error);
  // all converge: [9] is robust to model error, it just goes the long way round
  CHECK(ours.final_error < 0.5);
  CHECK(hw1.final_error < 0.5);
  CHECK(hw2.final_error < 0.5);
  CHECK(ours.ratio < 1.03);
  CHECK(hw2.ratio > 1.10);
  CHECK(hw2.ratio / ours.ratio > 1.08);
  CHECK(hw2.ratio > hw1.ratio + 0.05);  // the roll, not the spring model, bends HW2
}

TEST_CASE("hirai_wada: the lattice Jacobian is the model's, and bad node choices are config errors") {
  HiraiWadaController hw(method_context(HiraiWadaController::params(), hirai_wada_model(), 2));
  const Matrix& J = hw.model_jacobian();
  CHECK(J.allFinite());
  CHECK(std::fabs(J.determinant()) > 1e-3 * J.squaredNorm());
  // by symmetry of the default lattice about its vertical axis, a horizontal
  // pull moves the centre horizontally only, a vertical pull vertically only
  CHECK(std::fabs(J(1, 0)) < 1e-9 * J.norm());
  CHECK(std::fabs(J(0, 1)) < 1e-9 * J.norm());
  CHECK(J(0, 0) > 0.0);
  CHECK(J(1, 1) > 0.0);
  // springs all alike: stiffness cancels, so 0.5 and 5 give the same J
  auto stiff = hirai_wada_model();
  stiff["spring_constant"] = 5.0;
  HiraiWadaController hw_stiff(method_context(HiraiWadaController::params(), stiff, 2));
  CHECK((hw_stiff.model_jacobian() - J).norm() < 1e-9 * J.norm());

  auto bad = hirai_wada_model();
  bad["grasped_nodes"] = Ints{0};  // also fixed
  CHECK_THROWS_AS(HiraiWadaController(method_context(HiraiWadaController::params(), bad, 2)), ConfigError);
  CHECK_THROWS_AS(HiraiWadaController(method_context(HiraiWadaController::params(), hirai_wada_model(), 4)),
                  ConfigError);
}

TEST_CASE("ibvs: u = −λ Â⁻¹ Δη exactly, exponential decay with the exact Â") {
  IbvsController law(method_context(IbvsController::params(), {{"gain", 2.0}}, 2));
  law.reset(2);
  ControlOutput out(2);
  const Matrix A = (Matrix(2, 2) << 2.0, 1.0, -1.0, 3.0).finished();
  const Vector err = (Vector(2) << 4.0, -2.0).finished(), zero = Vector::Zero(2);
  law.update(ControlInput{0.0, kDt, err, zero, zero, A}, out);
  CHECK((A * out.u + 2.0 * err).norm() < 1e-12);
  CHECK(out.energy == doctest::Approx(10.0));
  // closed loop: Δη(t) = e^{−λt} Δη(0)
  Vector e = err;
  for (int k = 0; k < 250; ++k) {
    law.update(ControlInput{k * kDt, kDt, e, zero, zero, A}, out);
    e += kDt * A * out.u;
  }
  CHECK(e.norm() == doctest::Approx(err.norm() * std::pow(1.0 - 2.0 * kDt, 250)).epsilon(1e-9));
}
