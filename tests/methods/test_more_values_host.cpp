// Tasks with more feature values than robot axes through the host's loop:
// three tracked points (m = 6) in the linear test world, moved by one
// 2-axis mock robot (n = 2). Every online estimator with every law drives a
// reachable target to convergence; log.csv has n columns of x, u, ẋ, m of
// η, Δη, p and m × n of Â; summary.json says m and n; an unreachable target
// ends at the least-squares point without converging; and more robot axes
// than feature values is refused at the robots' table, in one line.
#include "cli/commands.hpp"
#include "softservo/types.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <Eigen/SVD>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

using namespace softservo;

namespace {

// s_j = s0_j + B_j x: the six rows of B, px per mm.
const Matrix kB = (Matrix(6, 2) << 2.0, 0.3, -0.4, 1.5, 1.0, -0.8, 0.6, 1.2, -1.2, 0.5, 0.9, 0.7).finished();
const Vector kS0 = (Vector(6) << 300, 200, 350, 220, 320, 260).finished();
const Vector kXStar = (Vector(2) << 10.0, -6.0).finished();

std::string vec2(double a, double b) {
  std::ostringstream s;
  s.precision(12);
  s << "[" << a << ", " << b << "]";
  return s.str();
}

// The pipeline with η* = `target` (6 values).
std::string pipeline(const Vector& target, const std::string& estimator, const std::string& controller) {
  std::ostringstream t;
  t << R"([task]
name = "linear-3-points-2-axes"
duration = 30.0
tolerance = 0.05
seed = 1

[tracker]
plugin = "linear"
initial_points = [[300.0, 200.0], [350.0, 220.0], [320.0, 260.0]]
B = [[2.0, 0.3], [-0.4, 1.5], [1.0, -0.8], [0.6, 1.2], [-1.2, 0.5], [0.9, 0.7]]
)";
  for (int j = 0; j < 3; ++j)
    t << "\n[[features]]\nplugin = \"point\"\npoints = [" << j
      << "]\ntarget = " << vec2(target(2 * j), target(2 * j + 1)) << "\n";
  t << "\n[estimator]\nplugin = \"" << estimator << "\"\nexplore = \"test_motions\"\ntest_step = 1.0\n";
  t << "\n[controller]\nplugin = \"" << controller << "\"\n";
  t << "\n[[robots]]\nplugin = \"mock\"\ndof = 2\ninitial_x = [0.0, 0.0]\n\n[safety]\nmax_velocity = 50.0\n";
  return t.str();
}

std::filesystem::path dir() {
  const auto d = std::filesystem::temp_directory_path() / "softservo_more_values_host";
  std::filesystem::create_directories(d);
  return d;
}

struct Ran {
  int code = -1;
  nlohmann::json summary;
  std::string header, err;
};

Ran run(const std::string& name, const std::string& text) {
  const auto config = dir() / (name + ".toml");
  std::ofstream(config) << text;
  host::CommonOptions common;
  common.plugin_paths = {SOFTSERVO_PLUGIN_DIR};
  host::RunCommandOptions opt;
  opt.config = config.string();
  opt.out_dir = (dir() / name).string();
  opt.force = true;
  opt.quiet = true;
  std::ostringstream err;
  auto* saved = std::cerr.rdbuf(err.rdbuf());
  Ran r;
  r.code = host::run_command(common, opt);
  std::cerr.rdbuf(saved);
  r.err = err.str();
  if (std::ifstream in(dir() / name / "summary.json"); in) r.summary = nlohmann::json::parse(in);
  if (std::ifstream in(dir() / name / "log.csv"); in) std::getline(in, r.header);
  return r;
}

bool has_column(const std::string& header, const std::string& name) {
  std::istringstream in(header);
  for (std::string c; std::getline(in, c, ',');)
    if (c == name) return true;
  return false;
}

}  // namespace

TEST_CASE("m = 6, n = 2 through the host: every online estimator with every law converges") {
  const Vector target = kS0 + kB * kXStar;
  for (const std::string est : {"broyden", "rls", "sliding_window", "ensemble"})
    for (const std::string law : {"robust_passivity", "passivity", "ibvs"}) {
      CAPTURE(est);
      CAPTURE(law);
      const Ran r = run(est + "_" + law, pipeline(target, est, law));
      INFO(r.err);
      CHECK(r.code == host::kExitOk);
      CHECK(r.summary.value("m", 0) == 6);
      CHECK(r.summary.value("n", 0) == 2);
      CHECK(r.summary.value("final_error_norm", 1e9) < 0.1);
    }
}

TEST_CASE("m = 6, n = 2: log.csv has n columns of x, u, ẋ, m of η, Δη, p, and Â's m × n") {
  const Ran r = run("columns", pipeline(kS0 + kB * kXStar, "broyden", "robust_passivity"));
  REQUIRE(r.code == host::kExitOk);
  for (const char* c : {"x0", "x1", "u0", "u1", "xdot1", "eta5", "err5", "p5", "z5", "etadot5", "A00", "A51"})
    CHECK_MESSAGE(has_column(r.header, c), c);
  for (const char* c : {"x2", "u2", "xdot2", "eta6", "A52", "A60"}) CHECK_MESSAGE(!has_column(r.header, c), c);
}

TEST_CASE("m = 6, n = 2: an unreachable target ends at the least-squares point, not converged") {
  Vector offset = Vector::Zero(6);
  offset(4) = 3.0;  // point 2 asked 3 px to the right of where the robot can put it
  const Ran r = run("unreachable", pipeline(kS0 + kB * kXStar + offset, "broyden", "robust_passivity"));
  CHECK(r.code == host::kExitNotConverged);
  CHECK(r.summary.value("stop_reason", std::string()) == "timeout");
  const Eigen::JacobiSVD<Matrix> svd(kB, Eigen::ComputeThinU);
  const Vector residual = offset - svd.matrixU() * (svd.matrixU().transpose() * offset);  // (I − P) offset
  CHECK(r.summary.value("final_error_norm", 0.0) == doctest::Approx(residual.norm()).epsilon(0.02));
}

TEST_CASE("more robot axes than feature values is refused at the robots' table, in one line") {
  std::string text = pipeline(kS0 + kB * kXStar, "broyden", "robust_passivity");
  const std::string from = "dof = 2\ninitial_x = [0.0, 0.0]";
  text.replace(text.find(from), from.size(), "dof = 7\ninitial_x = [0.0]");
  const Ran r = run("redundant", text);
  CHECK(r.code == host::kExitUsage);
  INFO(r.err);
  CHECK(r.err.rfind("error: " + (dir() / "redundant.toml").string() + ":", 0) == 0);
  CHECK(r.err.find("the features give m = 6 values but the robots have n = 7 coordinates; more robot axes than "
                   "feature values (a redundant robot) is not supported") != std::string::npos);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
}
