// Broyden (eq. 9): convergence under persistent excitation, no update for
// δx = 0, bounded under noise, bounded correction, and the Appendix
// initialisation phases (B1 slow motion, B2 test motions).
#include "estimators/broyden_estimator.hpp"
#include "estimators/broyden_update.hpp"
#include "linear_plant.hpp"
#include "method_context.hpp"

#include <doctest/doctest.h>

#include <random>

using namespace softservo;
using namespace softservo::estimators;
using softservo::testing::LinearPlant;
using softservo::testing::method_context;
using softservo::testing::random_jacobian;

namespace {

constexpr double kDt = 0.004;

BroydenEstimator make(int m, std::map<std::string, Value> overrides, std::uint64_t seed = 1) {
  return BroydenEstimator(method_context(BroydenEstimator::params(), overrides, m, 0, kDt, seed));
}

double rel_error(const Matrix& Ahat, const Matrix& A) { return (Ahat - A).norm() / A.norm(); }

// Feeds one cycle of observations (δη, δx) to the estimator.
void feed(BroydenEstimator& est, double t, const Vector& eta, const Vector& x, const Vector& deta, const Vector& dx) {
  est.update(EstimatorInput{t, kDt, eta, x, deta, dx});
}

}  // namespace

TEST_CASE("broyden converges to A on a random linear plant with persistently exciting motion") {
  for (int m : {2, 3, 4, 6}) {
    CAPTURE(m);
    const Matrix A = random_jacobian(m, 100 + m);
    for (double gain : {1.0, 0.1}) {
      CAPTURE(gain);
      // default filter (10 Hz) on: the same filter on δη and δx keeps δη_f = A δx_f
      auto est = make(m, {{"gain", gain}});
      est.reset(Vector::Zero(m), Vector::Zero(m));
      CHECK(rel_error(est.jacobian(), A) > 0.2);  // starts far: identity
      std::mt19937_64 rng(3);
      std::normal_distribution<double> n(0.0, 1e-3);
      Vector x = Vector::Zero(m), dx(m);
      for (int k = 0; k < 6000; ++k) {
        for (int i = 0; i < m; ++i) dx(i) = n(rng);
        x += dx;
        feed(est, k * kDt, A * x, x, A * dx, dx);
      }
      CHECK(rel_error(est.jacobian(), A) < 1e-3);
    }
  }
}

TEST_CASE("broyden leaves Â unchanged when δx = 0 (and below the threshold)") {
  const int m = 3;
  auto est = make(m, {{"initial", std::string("random")}, {"filter_cutoff", 0.0}, {"min_step", 1e-6}});
  est.reset(Vector::Zero(m), Vector::Zero(m));
  const Matrix before = est.jacobian();
  const Vector zero = Vector::Zero(m);
  const Vector big = Vector::Constant(m, 50.0);  // a large δη: noise, or the object settling
  for (int k = 0; k < 100; ++k) feed(est, k * kDt, zero, zero, big, zero);
  CHECK(est.jacobian() == before);
  const Vector tiny = Vector::Constant(m, 1e-7);  // ‖δx‖ < min_step
  for (int k = 0; k < 100; ++k) feed(est, k * kDt, zero, zero, big, tiny);
  CHECK(est.jacobian() == before);
  // a non-finite observation is skipped, Â stays finite
  Vector bad = zero;
  bad(0) = std::nan("");
  feed(est, 1.0, zero, zero, bad, Vector::Constant(m, 1e-3));
  CHECK(est.jacobian() == before);
}

TEST_CASE("broyden correction is bounded against the small-δx / large-δη case") {
  const int m = 2;
  Matrix A = Matrix::Identity(m, m);
  Vector scratch(m);
  BroydenSettings s{1.0, 1e-9, 0.1};
  const Vector dx = Vector::Constant(m, 1e-6);
  const Vector deta = Vector::Constant(m, 100.0);  // implies a Jacobian entry of ~1e8
  CHECK(broyden_update(A, deta, dx, s, scratch) == BroydenStep::Bounded);
  CHECK((A - Matrix::Identity(m, m)).norm() <= 0.1 * std::sqrt(2.0) + 1e-12);
  // an ordinary step is not bounded and is exactly eq. (9)
  Matrix B = Matrix::Identity(m, m);
  const Vector dx2(Vector::Constant(m, 0.01)), deta2(Vector::Constant(m, 0.011));
  BroydenSettings s2{0.5, 1e-9, 10.0};
  CHECK(broyden_update(B, deta2, dx2, s2, scratch) == BroydenStep::Updated);
  const Matrix expected = Matrix::Identity(m, m) + 0.5 * (deta2 - dx2) * dx2.transpose() / dx2.squaredNorm();
  CHECK((B - expected).norm() < 1e-15);
}

TEST_CASE("broyden with noisy observations and Γ = 0.01 stays bounded") {
  const int m = 3;
  const Matrix A = 100.0 * random_jacobian(m, 9);  // e.g. px per cm
  auto est = make(
      m, {{"gain", 0.01}, {"initial", std::string("given")}, {"matrix", Rows{{100, 0, 0}, {0, 100, 0}, {0, 0, 100}}}});
  est.reset(Vector::Zero(m), Vector::Zero(m));
  std::mt19937_64 rng(5);
  std::normal_distribution<double> pixel_noise(0.0, 0.5);  // px
  const double dt = kDt;
  Vector x = Vector::Zero(m), dx(m), noise_prev = Vector::Zero(m), noise(m);
  double worst_first = 0.0, worst_second = 0.0, largest = 0.0;
  const int cycles = 50000;  // 200 s
  for (int k = 0; k < cycles; ++k) {
    const double t = k * dt;
    for (int i = 0; i < m; ++i) dx(i) = 0.01 * dt * std::cos(2 * M_PI * 0.3 * (1 + 0.5 * i) * t);  // 1 cm/s
    x += dx;
    for (int i = 0; i < m; ++i) noise(i) = pixel_noise(rng);
    const Vector deta = A * dx + noise - noise_prev;
    noise_prev = noise;
    feed(est, t, A * x + noise, x, deta, dx);
    REQUIRE(est.jacobian().allFinite());
    const double e = rel_error(est.jacobian(), A);
    (k < cycles / 2 ? worst_first : worst_second) = std::max(k < cycles / 2 ? worst_first : worst_second, e);
    largest = std::max(largest, est.jacobian().norm());
  }
  // Per cycle the true flow is ~0.04 px against 0.7 px of differenced noise:
  // Â cannot be accurate, but it must not drift or grow.
  MESSAGE("noise: worst ‖Â − A‖/‖A‖ first half " << worst_first << ", second half " << worst_second << ", max ‖Â‖/‖A‖ "
                                                 << largest / A.norm());
  CHECK(largest < 3.0 * A.norm());
  CHECK(worst_second < 1.2 * worst_first);
}

TEST_CASE("broyden initial matrices: identity, given, random (deterministic per seed)") {
  const int m = 2;
  auto ident = make(m, {{"init_scale", 3.0}});
  CHECK(ident.jacobian().isApprox(3.0 * Matrix::Identity(m, m)));
  auto given = make(m, {{"initial", std::string("given")}, {"matrix", Rows{{1, 2}, {3, 4}}}});
  CHECK(given.jacobian()(0, 1) == 2.0);
  CHECK(given.jacobian()(1, 0) == 3.0);
  auto r1 = make(m, {{"initial", std::string("random")}}, 7);
  auto r2 = make(m, {{"initial", std::string("random")}}, 7);
  auto r3 = make(m, {{"initial", std::string("random")}}, 8);
  CHECK(r1.jacobian() == r2.jacobian());
  CHECK(r1.jacobian() != r3.jacobian());
  CHECK(r1.jacobian().cwiseAbs().maxCoeff() <= 1.0);
  CHECK_THROWS_AS(make(m, {{"initial", std::string("given")}}), ConfigError);
  CHECK_THROWS_AS(make(m, {{"initial", std::string("given")}, {"matrix", Rows{{1, 2, 3}, {3, 4, 5}}}}), ConfigError);
  CHECK_THROWS_AS(make(m, {{"v_slow", Doubles{1, 2, 3}}}), ConfigError);
}

namespace {

// Runs the Appendix initialisation phase on a linear plant: the host's order
// (update with this cycle's observations, then ask for the exploring command).
struct ExploreRun {
  int cycles = 0;
  Vector x_end;
};

ExploreRun explore(BroydenEstimator& est, LinearPlant& plant, int max_cycles) {
  const int m = static_cast<int>(plant.x.size());
  Vector eta_prev = plant.eta(), x_prev = plant.x, u(m);
  est.reset(eta_prev, x_prev);
  ExploreRun run;
  for (int k = 0; k < max_cycles; ++k) {
    const Vector eta = plant.eta();
    feed(est, k * kDt, eta, plant.x, eta - eta_prev, plant.x - x_prev);
    eta_prev = eta;
    x_prev = plant.x;
    if (!est.exploring(u)) {
      run.cycles = k;
      run.x_end = plant.x;
      return run;
    }
    plant.step(u, kDt);
  }
  run.cycles = -1;
  return run;
}

}  // namespace

TEST_CASE("broyden B1: random Â(0), slow motion until the flow error is small (Appendix)") {
  const int m = 2;
  const Matrix A = 400.0 * random_jacobian(m, 21);  // px per unit of x
  LinearPlant plant(A, Vector::Constant(m, 300.0));
  auto est = make(m, {{"initial", std::string("random")},
                      {"init_scale", 400.0},
                      {"explore", std::string("slow_motion")},
                      {"gain", 0.1},
                      {"v_slow", Doubles{0.02}},
                      {"small_error", 0.2},
                      {"explore_hold", 2.0}});
  const double err0 = rel_error(est.initial_matrix(), A);
  const ExploreRun run = explore(est, plant, 20000);
  REQUIRE(run.cycles > 0);  // ended by the flow-error test, not the 30 s timeout
  CHECK(run.cycles * kDt < 30.0);
  MESSAGE("B1: ‖Â − A‖/‖A‖ from " << err0 << " to " << rel_error(est.jacobian(), A) << " in " << run.cycles * kDt
                                  << " s");
  CHECK(rel_error(est.jacobian(), A) < 0.15);  // a start for the loop, which keeps refining it
  CHECK(est.flow_error() < 0.2);
  CHECK(run.x_end.norm() < 0.1);  // oscillated about the start instead of drifting off
}

TEST_CASE("broyden B2: local test motions along each axis give Â by central differences") {
  for (int m : {2, 3}) {
    const Matrix A = random_jacobian(m, 31 + m);
    LinearPlant plant(A, Vector::Zero(m));
    plant.x = Vector::LinSpaced(m, 0.1, 0.3);  // not at the origin: differences, not ratios
    auto est = make(m, {{"explore", std::string("test_motions")},
                        {"test_time", 0.5},
                        {"test_hold", 0.05},
                        {"test_step", Doubles{0.001}}});
    const Vector x0 = plant.x;
    const ExploreRun run = explore(est, plant, 100000);
    REQUIRE(run.cycles > 0);
    CHECK(rel_error(est.jacobian(), A) < 1e-9);
    CHECK((run.x_end - x0).norm() < 1e-9);  // back at the start
    // test_time per axis, less one way back per axis after the first, which
    // overlaps the next axis's way out: (0.5 − 2·0.05)/4 = 0.1 s each (each
    // leg may end one cycle late)
    CHECK(run.cycles * kDt == doctest::Approx(m * 0.5 - (m - 1) * 0.1).epsilon(0.05));
  }
}

TEST_CASE("broyden B2: the default test motions take at most 0.7 s per axis (1.32 s for 2, 2.54 s for 4)") {
  for (int m : {2, 4}) {
    CAPTURE(m);
    const Matrix A = 2000.0 * random_jacobian(m, 41 + m);  // px/m
    LinearPlant plant(A, Vector::Constant(m, 300.0));
    auto est = make(m, {{"explore", std::string("test_motions")}});
    const ExploreRun run = explore(est, plant, 100000);
    REQUIRE(run.cycles > 0);
    MESSAGE("m = " << m << ": test motions took " << run.cycles * kDt << " s");
    CHECK(run.cycles * kDt <= 0.7 * m);
    CHECK(rel_error(est.jacobian(), A) < 1e-9);
  }
}

TEST_CASE("broyden B2 under 1 px noise: the holds average the end points") {
  const int m = 2;
  const Matrix A = 2000.0 * random_jacobian(m, 51);  // px/m
  std::mt19937_64 rng(11);
  std::normal_distribution<double> pixel(0.0, 1.0);
  double err_hold = 0, err_nohold = 0;
  for (double hold : {0.15, 0.0}) {
    auto est = make(m, {{"explore", std::string("test_motions")}, {"test_hold", hold}});
    LinearPlant plant(A, Vector::Constant(m, 300.0));
    double sum = 0;
    const int trials = 20;
    for (int trial = 0; trial < trials; ++trial) {
      plant.x.setZero();
      Vector noise = Vector::Zero(m), eta_prev = plant.eta(), x_prev = plant.x, u(m);
      est.reset(eta_prev, x_prev);
      for (int k = 0; k < 100000; ++k) {
        for (int i = 0; i < m; ++i) noise(i) = pixel(rng);
        const Vector eta = plant.eta() + noise;
        feed(est, k * kDt, eta, plant.x, eta - eta_prev, plant.x - x_prev);
        eta_prev = eta;
        x_prev = plant.x;
        if (!est.exploring(u)) break;
        plant.step(u, kDt);
      }
      sum += rel_error(est.jacobian(), A);
    }
    (hold > 0 ? err_hold : err_nohold) = sum / trials;
  }
  MESSAGE("mean ‖Â − A‖/‖A‖ after test motions at 1 px: hold " << err_hold << ", no hold " << err_nohold);
  CHECK(err_hold < 0.6 * err_nohold);
}

namespace {

// The robot at rest under a control law that answers the noise: δx is a tiny
// noise-driven jitter, δη is the pixel noise. Returns max and min ‖Â‖/‖Â(0)‖.
std::pair<double, double> at_rest_norm_range(std::map<std::string, Value> overrides, double noise_px, double seconds,
                                             int eta_every = 1) {
  const int m = 2;
  const Matrix A = 2000.0 * random_jacobian(m, 61);  // px/m, like the default task
  Rows rows;
  for (int i = 0; i < m; ++i) rows.push_back({A(i, 0), A(i, 1)});
  overrides["initial"] = std::string("given");
  overrides["matrix"] = rows;
  auto est = make(m, overrides);
  std::mt19937_64 rng(13);
  std::normal_distribution<double> pixel(0.0, noise_px), jitter(0.0, 1e-6);  // 1 µm per cycle
  Vector x = Vector::Zero(m), eta = Vector::Constant(m, 300.0), eta_prev = eta, dx(m);
  est.reset(eta, x);
  const double n0 = est.jacobian().norm();
  double hi = 1.0, lo = 1.0;
  const int cycles = static_cast<int>(seconds / kDt);
  for (int k = 0; k < cycles; ++k) {
    for (int i = 0; i < m; ++i) dx(i) = jitter(rng);
    x += dx;
    if (k % eta_every == 0) {  // a fresh camera frame
      eta = A * x + Vector::Constant(m, 300.0);
      for (int i = 0; i < m; ++i) eta(i) += pixel(rng);
    }
    feed(est, k * kDt, eta, x, eta - eta_prev, dx);
    eta_prev = eta;
    REQUIRE(est.jacobian().allFinite());
    const double r = est.jacobian().norm() / n0;
    hi = std::max(hi, r);
    lo = std::min(lo, r);
  }
  return {hi, lo};
}

}  // namespace

TEST_CASE("broyden at rest under 1 px noise for 60 s: ‖Â‖ changes less than 2×") {
  for (int every : {1, 8}) {  // fresh η every cycle (sim.truth), or a 30 fps camera under a 250 Hz loop
    CAPTURE(every);
    for (double cutoff : {10.0, 2.0, 0.0}) {
      CAPTURE(cutoff);
      const auto [hi, lo] = at_rest_norm_range({{"filter_cutoff", cutoff}}, 1.0, 60.0, every);
      MESSAGE("every " << every << ", cut-off " << cutoff << " Hz: ‖Â‖/‖Â(0)‖ in [" << lo << ", " << hi << "]");
      CHECK(hi < 2.0);
      CHECK(lo > 0.5);
    }
  }
  // the same without the dead zone: the relative bound alone lets ‖Â‖ run away
  // (until the absolute bound, 10 × ‖Â(0)‖ for a given Â(0))
  const auto [hi, lo] = at_rest_norm_range({{"dead_zone", 0.0}}, 1.0, 60.0);
  MESSAGE("dead zone off: ‖Â‖/‖Â(0)‖ in [" << lo << ", " << hi << "]");
  CHECK(hi > 3.0);
  CHECK(hi <= 10.0 + 1e-9);
}

TEST_CASE("broyden without noise: the dead zone is empty, every update is eq. (9)") {
  const int m = 2;
  const Matrix A = random_jacobian(m, 71);
  auto with = make(m, {{"gain", 0.1}});
  auto without = make(m, {{"gain", 0.1}, {"dead_zone", 0.0}});
  with.reset(Vector::Zero(m), Vector::Zero(m));
  without.reset(Vector::Zero(m), Vector::Zero(m));
  Vector x = Vector::Zero(m), dx(m), eta_prev = Vector::Zero(m);
  Vector logged(with.log_columns().size()), logged_without(without.log_columns().size());
  int differ_after_start = 0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * kDt;
    // a slow, decaying motion: the small-δx end a converging task ends in
    for (int i = 0; i < m; ++i) dx(i) = 1e-3 * std::exp(-t) * std::cos(2 * M_PI * (0.5 + i) * t) * kDt;
    x += dx;
    const Vector eta = A * x;
    feed(with, t, eta, x, eta - eta_prev, dx);
    feed(without, t, eta, x, eta - eta_prev, dx);
    eta_prev = eta;
    with.log_values(logged);
    without.log_values(logged_without);
    if (k >= 8 && (logged(2) != 0.0) != (logged_without(2) != 0.0)) ++differ_after_start;  // `updated`
  }
  // The first 8 cycles, while σ̂ settles, are summed into one secant; every
  // cycle after updates (or not: δx below min_step) as without the dead zone.
  CHECK(differ_after_start == 0);
  CHECK((with.jacobian() - without.jacobian()).norm() < 1e-4 * A.norm());
}

namespace {

// A slow, persistently exciting motion (2 mm/s, like a task's approach) seen
// through 1 px of noise with a 30 fps camera: one cycle's flow (~0.01 px) is
// far below the noise, so only a secant over many cycles is informative.
// Returns ‖Â − A‖/‖A‖ after `seconds`, from Â(0) = A with its first column
// 30 % off.
double error_after_slow_noisy_motion(std::map<std::string, Value> overrides, int m, double seconds) {
  const Matrix A = 2000.0 * random_jacobian(m, 83);  // px/m
  Matrix A0 = A;
  A0.col(0) *= 1.3;
  Rows rows;
  for (int i = 0; i < m; ++i) {
    rows.emplace_back();
    for (int j = 0; j < m; ++j) rows.back().push_back(A0(i, j));
  }
  overrides["initial"] = std::string("given");
  overrides["matrix"] = rows;
  auto est = make(m, overrides);
  std::mt19937_64 rng(29);
  std::normal_distribution<double> pixel(0.0, 1.0);
  Vector x = Vector::Zero(m), eta = Vector::Constant(m, 300.0), eta_prev = eta, dx(m);
  est.reset(eta, x);
  const int cycles = static_cast<int>(seconds / kDt);
  for (int k = 0; k < cycles; ++k) {
    const double t = k * kDt;
    for (int i = 0; i < m; ++i) dx(i) = 0.002 * std::cos(2.0 * M_PI * 0.2 * (1.0 + 0.5 * i) * t) * kDt;
    x += dx;
    if (k % 8 == 0) {  // a fresh camera frame
      eta = A * x + Vector::Constant(m, 300.0);
      for (int i = 0; i < m; ++i) eta(i) += pixel(rng);
    }
    feed(est, t, eta, x, eta - eta_prev, dx);
    eta_prev = eta;
    REQUIRE(est.jacobian().allFinite());
  }
  return rel_error(est.jacobian(), A);
}

}  // namespace

TEST_CASE("broyden under 1 px noise keeps learning from a slow motion: a secant over cycles clears the dead zone") {
  for (int m : {2, 3, 4}) {
    CAPTURE(m);
    const Matrix A = 2000.0 * random_jacobian(m, 83);
    Matrix A0 = A;
    A0.col(0) *= 1.3;
    const double start = rel_error(A0, A);
    const double secant = error_after_slow_noisy_motion({{"filter_cutoff", 2.0}}, m, 30.0);
    // one cycle at a time (no secant): every pair is below the noise, Â(0) stays
    const double per_cycle = error_after_slow_noisy_motion({{"filter_cutoff", 2.0}, {"secant_horizon", 0.0}}, m, 30.0);
    MESSAGE("m = " << m << ": ‖Â − A‖/‖A‖ " << start << " at the start, " << per_cycle << " per cycle, " << secant
                   << " with the secant");
    CHECK(per_cycle == doctest::Approx(start).epsilon(0.02));
    CHECK(secant < 0.7 * start);
  }
}

namespace {

// Test motions on a plant whose column 0 is ~0 (the straight beam's push)
// (× push_scale) and column 1 clear, under `noise_px`; then a "law" that pushes x₀ at
// 5 mm/s. Returns the log's provisional and snr after the test motions, and
// how far x₀ had gone when the estimator asked to explore again (-1: never
// within `push` metres).
struct ProvisionalRun {
  double provisional = -1.0, snr = -1.0, relearned_at = -1.0;
};

ProvisionalRun push_after_test_motions(double noise_px, std::map<std::string, Value> overrides, double push,
                                       double push_scale = 1.0) {
  const int m = 2;
  Matrix A(m, m);
  A << 0.5 * push_scale, 2000.0, -0.2 * push_scale, 1500.0;  // px/m: column 0 moves η by 0.002 px over ±2 mm
  LinearPlant plant(A, Vector::Constant(m, 300.0));
  overrides["explore"] = std::string("test_motions");
  auto est = make(m, overrides);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> pixel(0.0, noise_px > 0.0 ? noise_px : 1.0);
  Vector eta = plant.eta(), eta_prev = eta, x_prev = plant.x, u(m), logged(est.log_columns().size());
  est.reset(eta, plant.x);
  ProvisionalRun r;
  const Vector push_speed = (Vector(m) << 0.005, 0.0).finished();
  bool law = false;
  double x_law = 0.0;
  for (int k = 0; k < 200000; ++k) {
    if (k % 8 == 0) {  // a 31 fps camera's fresh frame
      eta = plant.eta();
      if (noise_px > 0.0)
        for (int i = 0; i < m; ++i) eta(i) += pixel(rng);
    }
    feed(est, k * kDt, eta, plant.x, eta - eta_prev, plant.x - x_prev);
    eta_prev = eta;
    x_prev = plant.x;
    const bool exploring = est.exploring(u);
    if (!exploring && !law) {  // hand-over
      law = true;
      x_law = plant.x(0);
      est.log_values(logged);
      r.provisional = logged(5);
      r.snr = logged(6);
    } else if (exploring && law) {
      r.relearned_at = plant.x(0) - x_law;
      break;
    }
    if (law && plant.x(0) - x_law > push) break;
    plant.step(exploring ? u : push_speed, kDt);
  }
  return r;
}

}  // namespace

TEST_CASE("test motions under noise: a column below the noise leaves Â provisional, measured again 3 test steps on") {
  // beam_s_bend at 1 px: at rest the push column is below the noise of its central difference, and Â(0) had the
  // wrong sign of det in 4 of 12 seeds; each such run drove its grasped end out of the arm's reach.
  const std::map<std::string, Value> on{{"relearn_steps", 3.0}};
  const auto noisy = push_after_test_motions(1.0, on, 0.02);
  CHECK(noisy.provisional == 1.0);
  CHECK(noisy.snr < 3.0);
  // By default only reported: relearn_steps = 0.
  const auto reported = push_after_test_motions(1.0, {}, 0.02);
  CHECK(reported.provisional == 1.0);
  CHECK(reported.relearned_at < 0.0);
  // Relearned once x₀ is relearn_steps (3) × test_step (2 mm) from where the test motions ran: one cycle of
  // 5 mm/s (20 µm) late at most.
  CHECK(noisy.relearned_at == doctest::Approx(0.006).epsilon(0.01));
  const auto farther = push_after_test_motions(1.0, {{"relearn_steps", 5.0}}, 0.02);
  CHECK(farther.relearned_at == doctest::Approx(0.010).epsilon(0.01));
  // Off: min_snr = 0 takes every column as measured; max_relearns = 0 keeps a provisional Â.
  CHECK(push_after_test_motions(1.0, {{"min_snr", 0.0}, {"relearn_steps", 3.0}}, 0.02).provisional == 0.0);
  CHECK(push_after_test_motions(1.0, {{"min_snr", 0.0}, {"relearn_steps", 3.0}}, 0.02).relearned_at < 0.0);
  CHECK(push_after_test_motions(1.0, {{"max_relearns", std::int64_t{0}}, {"relearn_steps", 3.0}}, 0.02).relearned_at <
        0.0);
  // A push column 1000× larger (its part off the other column: 1.8 px over ±2 mm), held 1 s: resolved.
  const auto clear =
      push_after_test_motions(1.0, {{"test_hold", 1.0}, {"test_time", 4.0}, {"relearn_steps", 3.0}}, 0.02, 1000.0);
  CHECK(clear.provisional == 0.0);
  CHECK(clear.snr >= 3.0);
  // Without noise every column is resolved, however small: a noise-free run is unchanged.
  const auto exact = push_after_test_motions(0.0, on, 0.02);
  CHECK(exact.provisional == 0.0);
  CHECK(exact.relearned_at < 0.0);
}
