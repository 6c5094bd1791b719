// The estimators beyond the paper — rls, sliding_window, ensemble — and the
// guards they share with broyden (online_estimator.hpp): convergence under
// persistent excitation, RLS wind-up protection, the sliding window's
// abrupt forgetting, the ensemble's choice, and a bounded Â at rest under
// 1 px noise for every one of them.
#include "estimators/broyden_estimator.hpp"
#include "estimators/ensemble_estimator.hpp"
#include "estimators/rls_estimator.hpp"
#include "estimators/sliding_window_estimator.hpp"
#include "linear_plant.hpp"
#include "method_context.hpp"

#include <doctest/doctest.h>

#include <memory>
#include <random>

using namespace softservo;
using namespace softservo::estimators;
using softservo::testing::method_context;
using softservo::testing::random_jacobian;

namespace {

constexpr double kDt = 0.004;

double rel_error(const Matrix& Ahat, const Matrix& A) { return (Ahat - A).norm() / A.norm(); }

std::unique_ptr<Estimator> make(const std::string& kind, int m, std::map<std::string, Value> overrides = {}) {
  if (kind == "rls")
    return std::make_unique<RlsEstimator>(method_context(RlsEstimator::params(), overrides, m, 0, kDt));
  if (kind == "sliding_window")
    return std::make_unique<SlidingWindowEstimator>(
        method_context(SlidingWindowEstimator::params(), overrides, m, 0, kDt));
  if (kind == "ensemble")
    return std::make_unique<EnsembleEstimator>(method_context(EnsembleEstimator::params(), overrides, m, 0, kDt));
  return std::make_unique<BroydenEstimator>(method_context(BroydenEstimator::params(), overrides, m, 0, kDt));
}

// Random persistently exciting steps on η = A x; `A_of(k)` may change the plant.
template <class F>
void drive(Estimator& est, int m, int cycles, F A_of, std::uint64_t seed = 3, int first = 0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1e-3);
  Vector x = Vector::Zero(m), dx(m);
  for (int k = first; k < first + cycles; ++k) {
    for (int i = 0; i < m; ++i) dx(i) = n(rng);
    x += dx;
    const Matrix A = A_of(k);
    est.update(EstimatorInput{k * kDt, kDt, A * x, x, A * dx, dx});
  }
}

// A smooth motion, as a robot makes: coordinate i oscillates at its own
// frequency, so every direction is excited.
template <class F>
void drive_smooth(Estimator& est, int m, int cycles, F A_of, int first) {
  Vector x(m), x_prev(m);
  const auto pos = [&](int k, Vector& out) {
    for (int i = 0; i < m; ++i) out(i) = 0.01 * std::sin(2 * M_PI * (0.7 + 0.45 * i) * k * kDt + i);
  };
  pos(first - 1, x_prev);
  for (int k = first; k < first + cycles; ++k) {
    pos(k, x);
    const Matrix A = A_of(k);
    est.update(EstimatorInput{k * kDt, kDt, A * x, x, A * (x - x_prev), x - x_prev});
    x_prev = x;
  }
}

}  // namespace

TEST_CASE("rls, sliding_window and ensemble converge to A under persistent excitation") {
  for (const std::string kind : {"rls", "sliding_window", "ensemble"}) {
    for (int m : {2, 3, 4, 6}) {
      CAPTURE(kind);
      CAPTURE(m);
      const Matrix A = random_jacobian(m, 200 + m);
      auto est = make(kind, m);
      est->reset(Vector::Zero(m), Vector::Zero(m));
      CHECK(rel_error(est->jacobian(), A) > 0.2);
      drive(*est, m, 1500, [&](int) { return A; });
      CHECK(rel_error(est->jacobian(), A) < 1e-6);
    }
  }
}

TEST_CASE("rls: no wind-up when one direction goes unexcited for a long time") {
  const int m = 2;
  const Matrix A = random_jacobian(m, 301);
  RlsEstimator est(method_context(RlsEstimator::params(), {{"forgetting", 0.98}, {"filter_cutoff", 0.0}}, m, 0, kDt));
  est.reset(Vector::Zero(m), Vector::Zero(m));
  drive(est, m, 1000, [&](int) { return A; });
  REQUIRE(rel_error(est.jacobian(), A) < 1e-6);
  // 20 s of motion along x_1 only: without protection P's x_2 direction
  // would grow by 1/0.98 per sample, to ~10^43
  Vector x = Vector::Zero(m), dx = Vector::Zero(m);
  double worst_trace = 0.0;
  for (int k = 0; k < 5000; ++k) {
    dx(0) = 1e-3 * std::cos(0.01 * k);
    x += dx;
    est.update(EstimatorInput{k * kDt, kDt, A * x, x, A * dx, dx});
    worst_trace = std::max(worst_trace, est.covariance().trace());
  }
  MESSAGE("largest trace P " << worst_trace << " (cap " << m * 100.0 << ")");
  CHECK(worst_trace <= m * 100.0 * (1 + 1e-12));
  CHECK(rel_error(est.jacobian(), A) < 1e-6);  // the unexcited column was kept
}

TEST_CASE("sliding_window: after a change of the plant, Â is the new plant's once the window turns over") {
  const int m = 3;
  const Matrix A1 = random_jacobian(m, 401), A2 = 2.0 * random_jacobian(m, 402);
  SlidingWindowEstimator est(method_context(SlidingWindowEstimator::params(),
                                            {{"window", std::int64_t{100}}, {"filter_cutoff", 0.0}}, m, 0, kDt));
  est.reset(Vector::Zero(m), Vector::Zero(m));
  // A smooth motion: after a change that makes Â four times too small in some
  // direction, a white-noise motion would look like measurement noise to the
  // dead zone (noise_estimator.hpp); a robot's smooth one does not.
  drive_smooth(
      est, m, 500, [&](int) { return A1; }, 0);
  CHECK(rel_error(est.jacobian(), A1) < 1e-6);
  drive_smooth(
      est, m, 50, [&](int) { return A2; }, 500);
  const double half = rel_error(est.jacobian(), A2);
  drive_smooth(
      est, m, 300, [&](int) { return A2; }, 550);
  MESSAGE("halfway through the window: " << half << ", after: " << rel_error(est.jacobian(), A2));
  CHECK(half > 0.1);
  CHECK(rel_error(est.jacobian(), A2) < 1e-4);
}

TEST_CASE("ensemble: uses the member that predicts best, and logs which") {
  const int m = 2;
  const Matrix A = 50.0 * random_jacobian(m, 501);
  // a Broyden with a tiny gain learns slowly: rls predicts better within a second
  auto est = make("ensemble", m, {{"members", Strings{"broyden", "rls"}}, {"gain", 1e-4}});
  est->reset(Vector::Zero(m), Vector::Zero(m));
  const auto cols = est->log_columns();
  REQUIRE(cols.size() >= 3);
  CHECK(cols[0] == "member");
  CHECK(cols[1] == "error_broyden");
  CHECK(cols[2] == "error_rls");
  Vector logged(static_cast<Eigen::Index>(cols.size()));
  est->log_values(logged);
  CHECK(logged(0) == 0.0);  // starts with the first member
  drive(*est, m, 1000, [&](int) { return A; });
  est->log_values(logged);
  MESSAGE("average prediction errors: broyden " << logged(1) << ", rls " << logged(2));
  CHECK(logged(0) == 1.0);
  CHECK(logged(2) < 0.1 * logged(1));
  // it hands out rls's Â: the same as an rls alone fed the same cycles
  auto rls = make("rls", m, {});
  rls->reset(Vector::Zero(m), Vector::Zero(m));
  drive(*rls, m, 1000, [&](int) { return A; });
  CHECK(est->jacobian() == rls->jacobian());
  // (1e-4, not exact: with Â(0) = I against a 50× larger plant, the motion
  // Â(0) cannot explain counts as noise until Â has learnt, and the dead
  // zone slows the first seconds)
  CHECK(rel_error(est->jacobian(), A) < 1e-4);
  // members read their own parameters, and reject what they reject
  CHECK_THROWS_AS(make("ensemble", m, {{"members", Strings{}}}), ConfigError);
}

TEST_CASE("every online estimator at rest under 1 px noise for 60 s: ‖Â‖ changes less than 2×") {
  const int m = 2;
  const Matrix A = 2000.0 * random_jacobian(m, 61);  // px/m, like the default task
  Rows rows;
  for (int i = 0; i < m; ++i) rows.push_back({A(i, 0), A(i, 1)});
  for (const std::string kind : {"broyden", "rls", "sliding_window", "ensemble"}) {
    for (int every : {1, 8}) {  // fresh η every cycle, or a 30 fps camera under the 250 Hz loop
      CAPTURE(kind);
      CAPTURE(every);
      auto est = make(kind, m, {{"initial", std::string("given")}, {"matrix", rows}});
      std::mt19937_64 rng(17);
      std::normal_distribution<double> pixel(0.0, 1.0), jitter(0.0, 1e-6);
      Vector x = Vector::Zero(m), eta = Vector::Constant(m, 300.0), eta_prev = eta, dx(m);
      est->reset(eta, x);
      const double n0 = est->jacobian().norm();
      double hi = 1.0, lo = 1.0;
      for (int k = 0; k < 15000; ++k) {
        for (int i = 0; i < m; ++i) dx(i) = jitter(rng);
        x += dx;
        if (k % every == 0) {
          eta = A * x + Vector::Constant(m, 300.0);
          for (int i = 0; i < m; ++i) eta(i) += pixel(rng);
        }
        const Vector deta = eta - eta_prev;
        est->update(EstimatorInput{k * kDt, kDt, eta, x, deta, dx});
        eta_prev = eta;
        REQUIRE(est->jacobian().allFinite());
        hi = std::max(hi, est->jacobian().norm() / n0);
        lo = std::min(lo, est->jacobian().norm() / n0);
      }
      MESSAGE(kind << ", every " << every << ": ‖Â‖/‖Â(0)‖ in [" << lo << ", " << hi << "]");
      CHECK(hi < 2.0);
      CHECK(lo > 0.5);
    }
  }
}
