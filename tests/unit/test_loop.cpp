// End-to-end runs of the linear test world in virtual time.
#include "config/document.hpp"
#include "run/loop.hpp"
#include "test_support.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

using namespace softservo;
using namespace softservo::host;

namespace {

struct Run {
  PipelineConfig cfg;
  RunResult result;
};

Run run_linear(const std::vector<std::string>& overrides, const std::string& out_dir = "") {
  auto registry = softservo::testing::build_registry();
  Run r;
  r.cfg = ConfigDocument::load(softservo::testing::source_path("configs/linear_point_2dof.toml"), overrides)
              .resolve(*registry);
  auto p = Pipeline::build(r.cfg, *registry);
  RunOptions opt;
  opt.out_dir = out_dir;
  r.result = run_pipeline(p, r.cfg, opt);
  return r;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    auto comma = line.find(',', start);
    out.push_back(line.substr(start, comma - start));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

}  // namespace

TEST_CASE("the default linear task converges and writes the run outputs") {
  const std::string dir = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/linear-default";
  std::filesystem::remove_all(dir);
  auto r = run_linear({}, dir);
  CHECK(r.result.converged);
  CHECK(r.result.stop.is(StopKind::Converged));
  CHECK(r.result.final_error.cwiseAbs().maxCoeff() < 1.0);

  std::ifstream log(dir + "/log.csv");
  std::string header;
  std::getline(log, header);
  const auto cols = split(header);
  for (const char* c : {"t", "x0", "s0", "s1", "eta0", "err0", "u0", "p0", "H", "A00", "A11", "z0", "etadot0"})
    CHECK(std::find(cols.begin(), cols.end(), c) != cols.end());
  long rows = 0;
  std::string line;
  while (std::getline(log, line)) {
    CHECK(split(line).size() == cols.size());
    ++rows;
  }
  CHECK(rows == r.result.cycles);

  nlohmann::json summary = nlohmann::json::parse(std::ifstream(dir + "/summary.json"));
  CHECK(summary["converged"] == true);
  CHECK(summary["cycles"] == r.result.cycles);
  for (const char* key : {"stop_reason", "time_s", "converge_time_s", "final_error", "final_error_norm", "wall_time_s",
                          "cycle_time_us", "deadline_misses"})
    CHECK(summary.contains(key));
  CHECK(std::filesystem::exists(dir + "/config.toml"));
}

TEST_CASE("model-free: the same task through a camera rolled by 30 degrees converges") {
  auto r = run_linear({"tracker.roll_deg=30"});
  CHECK(r.result.converged);
}

TEST_CASE("virtual time is deterministic") {
  auto a = run_linear({"tracker.noise_px=0.3"});
  auto b = run_linear({"tracker.noise_px=0.3"});
  CHECK(a.result.cycles == b.result.cycles);
  CHECK(a.result.final_error == b.result.final_error);
}

TEST_CASE("an unreachable duration ends in timeout, exit state not converged") {
  auto r = run_linear({"task.duration=1.0"});
  CHECK_FALSE(r.result.converged);
  CHECK(r.result.stop.is(StopKind::Timeout));
  CHECK(r.result.time_s == doctest::Approx(1.0));
}

TEST_CASE("the safety layer clips every command to max_velocity") {
  const std::string dir = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/linear-limited";
  auto r = run_linear({"safety.max_velocity=2.0"}, dir);
  std::ifstream log(dir + "/log.csv");
  std::string header, line;
  std::getline(log, header);
  const auto cols = split(header);
  const auto u0 = std::find(cols.begin(), cols.end(), "u0") - cols.begin();
  double peak = 0.0;
  while (std::getline(log, line)) {
    auto v = split(line);
    peak = std::max({peak, std::abs(std::stod(v[u0])), std::abs(std::stod(v[u0 + 1]))});
  }
  CHECK(peak <= 2.0 + 1e-9);
  CHECK(peak > 1.0);
}

TEST_CASE("the optional point filter smooths noisy points and the task still converges") {
  auto rms_flow = [](const std::string& dir) {
    std::ifstream log(dir + "/log.csv");
    std::string header, line;
    std::getline(log, header);
    const auto cols = split(header);
    const auto col = std::find(cols.begin(), cols.end(), "etadot0") - cols.begin();
    double sum = 0.0;
    long n = 0;
    while (std::getline(log, line)) {
      const double v = std::stod(split(line)[col]);
      sum += v * v;
      ++n;
    }
    return std::sqrt(sum / n);
  };
  const std::string base = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/linear-filter";
  auto raw = run_linear({"tracker.noise_px=0.5", "task.duration=8"}, base + "-off");
  auto filtered = run_linear({"tracker.noise_px=0.5", "task.duration=8", "filter.enabled=true"}, base + "-on");
  CHECK(filtered.cfg.filter.enabled);
  // Measured flow is dominated by differentiated pixel noise: the filter must cut it clearly.
  CHECK(rms_flow(base + "-on") < 0.7 * rms_flow(base + "-off"));
  auto converged = run_linear({"tracker.noise_px=0.5", "filter.enabled=true"});
  CHECK(converged.result.converged);
}
