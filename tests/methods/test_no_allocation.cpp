// The [loop] methods of every component of the methods (Feature::eval,
// Estimator::update / exploring / jacobian, Controller::update) must not
// allocate: every heap allocation is counted while they run in steady state.
#include "controllers/hirai_wada_controller.hpp"
#include "controllers/ibvs_controller.hpp"
#include "controllers/passivity_controllers.hpp"
#include "estimators/broyden_estimator.hpp"
#include "estimators/ensemble_estimator.hpp"
#include "estimators/fixed_estimator.hpp"
#include "estimators/least_squares_estimator.hpp"
#include "estimators/rls_estimator.hpp"
#include "estimators/sliding_window_estimator.hpp"
#include "features/angle_feature.hpp"
#include "features/centerline_feature.hpp"
#include "features/curvature_feature.hpp"
#include "features/distance_feature.hpp"
#include "features/fourier_contour_feature.hpp"
#include "features/moments_feature.hpp"
#include "features/point_feature.hpp"
#include "method_context.hpp"

#include <doctest/doctest.h>

#include <atomic>
#include <cmath>
#include <cstddef>
#include <memory>

namespace {
std::atomic<long> g_allocations{0};
bool g_counting = false;
}  // namespace

// Eigen allocates with std::malloc, not operator new: interpose the C
// allocator itself (glibc's __libc_* do the work), which also sees new.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* malloc(std::size_t n) {
  if (g_counting) ++g_allocations;
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  if (g_counting) ++g_allocations;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  if (g_counting) ++g_allocations;
  return __libc_realloc(p, n);
}
}

using namespace softservo;
using softservo::testing::method_context;

namespace {

// Counts allocations made by f, run `cycles` times after `warmup` uncounted runs.
template <class F>
long allocations(F&& f, int warmup = 3, int cycles = 50) {
  for (int i = 0; i < warmup; ++i) f(i);
  g_allocations = 0;
  g_counting = true;
  for (int i = warmup; i < warmup + cycles; ++i) f(i);
  g_counting = false;
  return g_allocations.load();
}

}  // namespace

TEST_CASE("feature eval does not allocate") {
  std::vector<std::pair<std::unique_ptr<Feature>, int>> fs;
  fs.emplace_back(std::make_unique<features::PointFeature>(method_context(features::PointFeature::params(), {}, 2, 1)),
                  1);
  fs.emplace_back(std::make_unique<features::DistanceFeature>(
                      method_context(features::DistanceFeature::params(), {{"mode", std::string("norm")}}, 1, 3)),
                  3);
  fs.emplace_back(std::make_unique<features::AngleFeature>(method_context(features::AngleFeature::params(), {}, 1, 2)),
                  2);
  fs.emplace_back(
      std::make_unique<features::CurvatureFeature>(method_context(features::CurvatureFeature::params(), {}, 1, 3)), 3);
  fs.emplace_back(std::make_unique<features::FourierContourFeature>(
                      method_context(features::FourierContourFeature::params(), {}, 12, 16)),
                  16);
  fs.emplace_back(
      std::make_unique<features::MomentsFeature>(method_context(features::MomentsFeature::params(), {}, 4, 12)), 12);
  fs.emplace_back(std::make_unique<features::CenterlineFeature>(method_context(
                      features::CenterlineFeature::params(), {{"parameter", std::string("chord")}}, 8, 20)),
                  20);
  for (auto& [f, n] : fs) {
    Vector s = Vector::LinSpaced(2 * n, 10.0, 300.0);
    s(1) += 17.0;
    for (int k = 3; k < s.size(); k += 2) s(k) += 40.0 * std::sin(0.7 * k);  // not collinear: the main paths
    Vector eta(f->dimension());
    Matrix jac(f->dimension(), 2 * n);
    CHECK(allocations([&](int i) {
            s(0) += 0.01 * i;
            f->eval(s, eta, jac);
          }) == 0);
  }
}

TEST_CASE("estimator update and exploration do not allocate") {
  for (int m : {2, 3, 6}) {
    CAPTURE(m);
    std::vector<std::unique_ptr<Estimator>> es;
    es.push_back(
        std::make_unique<estimators::BroydenEstimator>(method_context(estimators::BroydenEstimator::params(), {}, m)));
    es.push_back(std::make_unique<estimators::BroydenEstimator>(
        method_context(estimators::BroydenEstimator::params(), {{"explore", std::string("slow_motion")}}, m)));
    es.push_back(std::make_unique<estimators::BroydenEstimator>(
        method_context(estimators::BroydenEstimator::params(),
                       {{"explore", std::string("test_motions")}, {"test_step", Doubles{1e-4}}}, m)));
    es.push_back(std::make_unique<estimators::RlsEstimator>(method_context(estimators::RlsEstimator::params(), {}, m)));
    es.push_back(std::make_unique<estimators::SlidingWindowEstimator>(
        method_context(estimators::SlidingWindowEstimator::params(), {{"window", std::int64_t{50}}}, m)));
    es.push_back(std::make_unique<estimators::EnsembleEstimator>(
        method_context(estimators::EnsembleEstimator::params(),
                       {{"explore", std::string("test_motions")}, {"test_step", Doubles{1e-4}}}, m)));
    Rows I(static_cast<std::size_t>(m), std::vector<double>(static_cast<std::size_t>(m), 0.0));
    Rows deg = I;
    for (int i = 0; i < m; ++i) I[i][i] = deg[i][i] = 2.0;
    es.push_back(std::make_unique<estimators::FixedEstimator>(
        method_context(estimators::FixedEstimator::params(), {{"matrix", I}}, m)));
    const int l = 3 * m;  // each η_i: constant + x_i + x_i²
    es.push_back(std::make_unique<estimators::LeastSquaresEstimator>(method_context(
        estimators::LeastSquaresEstimator::params(), {{"degrees", deg}, {"parameters", Doubles(l, 0.5)}}, m)));
    for (auto& e : es) {
      Vector x = Vector::Zero(m), eta = Vector::Zero(m), deta(m), dx(m), u(m);
      e->reset(eta, x);
      CHECK(allocations(
                [&](int i) {
                  const double t = i * 0.004;
                  dx = Vector::Constant(m, 1e-4 * std::cos(t));  // no allocation: fixed size
                  deta = 2.0 * dx;
                  deta(0) += 1e-4 * ((i * 7919) % 13 - 6);  // a little noise: the dead zone and the median run
                  x += dx;
                  eta += deta;
                  e->update(EstimatorInput{t, 0.004, eta, x, deta, dx});
                  e->exploring(u);
                  (void)e->jacobian();
                },
                3, 400) == 0);
    }
  }
}

TEST_CASE("control-law update does not allocate") {
  for (int m : {2, 4, 6}) {
    CAPTURE(m);
    std::vector<std::unique_ptr<Controller>> cs;
    cs.push_back(std::make_unique<controllers::PassivityController>(
        method_context(controllers::PassivityController::params(), {}, m)));
    cs.push_back(std::make_unique<controllers::RobustPassivityController>(
        method_context(controllers::RobustPassivityController::params(), {{"max_velocity", Doubles{0.1}}}, m)));
    cs.push_back(
        std::make_unique<controllers::IbvsController>(method_context(controllers::IbvsController::params(), {}, m)));
    if (m == 2)
      cs.push_back(std::make_unique<controllers::HiraiWadaController>(
          method_context(controllers::HiraiWadaController::params(), {}, m)));
    const Matrix A = Matrix::Identity(m, m) + 0.1 * Matrix::Ones(m, m);
    for (auto& c : cs) {
      c->reset(m);
      ControlOutput out(m);
      Vector err = Vector::LinSpaced(m, -30.0, 40.0), zero = Vector::Zero(m);
      CHECK(allocations([&](int i) {
              err *= 0.999;
              c->update(ControlInput{i * 0.004, 0.004, err, zero, zero, A}, out);
            }) == 0);
    }
  }
}

TEST_CASE("the allocation counter sees allocations (so the checks above can fail)") {
  CHECK(allocations([](int i) {
          Vector v = Vector::Constant(64 + i, 1.0);  // heap
          CHECK(v.sum() > 0.0);
        }) >= 50);
}

TEST_CASE("the SDK's RobustSolver::solve does not allocate, on either path (every law relies on it)") {
  for (int m : {2, 3, 4, 6, 8}) {
    CAPTURE(m);
    RobustSolver solver(m);
    Vector y = Vector::Ones(m), u(m);
    const Matrix well = Matrix::Identity(m, m) + 0.1 * Matrix::Ones(m, m);
    Matrix singular = well;
    singular.col(0) = singular.col(1);
    double condition = 0.0;
    // the LU path, then the condition it left to compute on demand
    CHECK(allocations([&](int) {
            solver.solve(well, y, u);
            condition += solver.last_condition();
          }) == 0);
    CHECK(solver.last_path() == RobustSolver::Path::lu);
    CHECK(condition > 0.0);
    CHECK(allocations([&](int) { solver.solve(singular, y, u); }) == 0);
    CHECK(solver.last_path() == RobustSolver::Path::svd);
  }
}
