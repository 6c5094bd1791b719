// Convergence judged above the noise (run/convergence_judge.hpp), the noise
// it reports, and the host's bound on exploration.
#include "config/document.hpp"
#include "run/convergence_judge.hpp"
#include "run/loop.hpp"
#include "test_support.hpp"

#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <random>

using namespace softservo;
using namespace softservo::host;

namespace {

constexpr double kDt = 0.004, kSettle = 0.5;  // a window of 125 cycles

Vector vec(std::initializer_list<double> v) {
  Vector out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out(i++) = x;
  return out;
}

// Feeds `cycles` samples from `error(k)`; returns the cycle that converged, or -1.
template <class F>
long first_converged(ConvergenceJudge& judge, long cycles, F error, int fresh_every = 1) {
  for (long k = 0; k < cycles; ++k)
    if (judge.add(static_cast<double>(k) * kDt, error(k), k % fresh_every == 0)) return k;
  return -1;
}

// The linear task; `estimator` replaces its [estimator] table when given.
RunResult run_linear(const std::vector<std::string>& overrides, const std::string& out_dir = "",
                     const std::string& estimator = "") {
  auto registry = softservo::testing::build_registry();
  registry->add_directory(SOFTSERVO_TEST_PLUGIN_DIR);
  const std::string path = softservo::testing::source_path("configs/linear_point_2dof.toml");
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!estimator.empty()) {
    const auto from = text.find("[estimator]"), to = text.find("[controller]");
    REQUIRE(from != std::string::npos);
    REQUIRE(to > from);
    text.replace(from, to - from, "[estimator]\n" + estimator + "\n\n");
  }
  const PipelineConfig cfg = ConfigDocument::parse(text, path, overrides).resolve(*registry);
  auto p = Pipeline::build(cfg, *registry);
  RunOptions opt;
  opt.out_dir = out_dir;
  opt.quiet = true;
  return run_pipeline(p, cfg, opt);
}

}  // namespace

TEST_CASE("without noise the judge is the classic rule: every sample in the band for settle seconds") {
  ConvergenceJudge judge(vec({1.0, 1.0}), kSettle, kDt);
  // Inside the band from cycle 10 on: converged once 125 in-band cycles passed.
  const long at = first_converged(judge, 1000, [](long k) { return vec({k < 10 ? 5.0 : 0.9, -0.5}); });
  CHECK(at == 10 + 125 - 1);
  CHECK(judge.window_start() == doctest::Approx(10 * kDt));
  CHECK(judge.noise_known());
  CHECK(judge.noise().maxCoeff() < 1e-12);  // constant samples: no second differences

  // An excursion far beyond what the window's noise explains, once in every window: never converged.
  ConvergenceJudge strict(vec({1.0}), kSettle, kDt);
  CHECK(first_converged(strict, 1000, [](long k) { return vec({k % 100 == 0 ? 3.0 : 0.5}); }) == -1);
  // A small one (1.2 against a tolerance of 1) is what noise does: the mean decides.
  ConvergenceJudge lenient(vec({1.0}), kSettle, kDt);
  CHECK(first_converged(lenient, 1000, [](long k) { return vec({k % 100 == 0 ? 1.2 : 0.5}); }) == 124);
}

TEST_CASE("a trajectory that passes through the band is not converged, though its window mean is zero") {
  ConvergenceJudge judge(vec({1.0}), kSettle, kDt);
  // From +3 to −3 in 125 cycles, no noise: mean ≈ 0, samples far outside.
  CHECK(first_converged(judge, 125, [](long k) { return vec({3.0 - 6.0 * static_cast<double>(k) / 124.0}); }) == -1);
  CHECK(judge.noise()(0) < 1e-9);  // a straight line has no second differences: not mistaken for noise
}

TEST_CASE("with noise wider than the tolerance the window mean converges and the noise is measured") {
  for (const double sigma : {0.5, 1.0, 2.0}) {
    CAPTURE(sigma);
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, sigma);
    ConvergenceJudge judge(vec({1.0, 1.0}), kSettle, kDt);
    // True error 0.3 px; a new measurement every 8 cycles (30 fps at 4 ms), held between.
    Vector held = vec({0.0, 0.0});
    auto error = [&](long k) {
      if (k % 8 == 0) held = vec({0.3 + noise(rng), -0.3 + noise(rng)});
      return held;
    };
    const long at = first_converged(judge, 5000, error, 8);
    CHECK(at >= 124);
    CHECK(at < 1000);
    REQUIRE(judge.noise_known());
    CHECK(judge.noise()(0) == doctest::Approx(sigma).epsilon(0.5));
    CHECK(judge.noise()(1) == doctest::Approx(sigma).epsilon(0.5));
  }
  // The classic rule would almost never pass this: no 125 cycles in a row inside ±1 at σ = 1.
}

TEST_CASE("a noisy error whose mean sits outside the tolerance is not converged") {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.5);
  ConvergenceJudge judge(vec({1.0}), kSettle, kDt);
  CHECK(first_converged(judge, 5000, [&](long) { return vec({1.6 + noise(rng)}); }) == -1);
}

TEST_CASE("restart empties the window: exploring or holding cycles do not count") {
  ConvergenceJudge judge(vec({1.0}), kSettle, kDt);
  for (long k = 0; k < 100; ++k) CHECK_FALSE(judge.add(static_cast<double>(k) * kDt, vec({0.1}), true));
  judge.restart();
  long k = 100;
  while (!judge.add(static_cast<double>(k) * kDt, vec({0.1}), true)) ++k;
  CHECK(k == 100 + 124);
  CHECK(judge.window_start() == doctest::Approx(100 * kDt));
}

TEST_CASE("a noisy linear task converges with a tolerance below its noise, reports the noise and warns") {
  const std::string dir = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/linear-noise-below-tolerance";
  std::filesystem::remove_all(dir);
  const RunResult r = run_linear({"tracker.noise_px=1.0", "task.tolerance=0.8", "filter.enabled=true"}, dir);
  CHECK(r.converged);
  REQUIRE(r.noise);
  const nlohmann::json summary = nlohmann::json::parse(std::ifstream(dir + "/summary.json"));
  REQUIRE(summary["noise"].is_array());
  CHECK(summary["noise"].size() == 2);
  CHECK(summary["noise_window_s"].get<double>() == doctest::Approx(0.5));
  CHECK(summary["init_time_s"].get<double>() <= summary["time_s"].get<double>());
  // The final error is near the target, well inside a few noise levels.
  CHECK(r.final_error.cwiseAbs().maxCoeff() < 4.0);
  // A tolerance far below the measured noise is named with both numbers.
  const RunResult tight = run_linear({"tracker.noise_px=1.0", "task.tolerance=0.05", "task.duration=6"});
  REQUIRE(tight.noise);
  const std::string warning = noise_warning(tight, Vector::Constant(2, 0.05));
  CHECK(warning.rfind("warning: ", 0) == 0);
  CHECK(warning.find("tolerance 0.05") != std::string::npos);
  CHECK(warning.find("η[0]") != std::string::npos);
  CHECK(noise_warning(tight, Vector::Constant(2, 100.0)).empty());
}

TEST_CASE("noise-free runs keep their summary noise near zero") {
  const RunResult r = run_linear({});
  CHECK(r.converged);
  REQUIRE(r.noise);
  CHECK(r.noise->maxCoeff() < 0.05);
}

TEST_CASE("an estimator that never stops exploring is stopped at task.max_explore_time") {
  const RunResult r = run_linear({"task.max_explore_time=2", "task.duration=30"}, "", "plugin = \"broken_endless\"");
  CHECK(r.stop.is(StopKind::Fault));
  CHECK(r.stop.cause == FaultCause::Exploration);
  CHECK(r.stop.message.find("max_explore_time") != std::string::npos);
  CHECK(r.time_s == doctest::Approx(2.0).epsilon(0.01));
  CHECK(r.init_time_s <= r.time_s);
}

TEST_CASE("a run that times out while exploring reports init_time_s no later than time_s") {
  const RunResult r = run_linear({"task.duration=1.5"}, "", "plugin = \"broken_endless\"");
  CHECK(r.stop.is(StopKind::Timeout));
  CHECK(r.init_time_s <= r.time_s);
  CHECK(r.init_time_s == doctest::Approx(r.time_s));
}
