// The configs/shape tasks end to end through the host (issue 16, item 4):
// each converges with Broyden and robust passivity (also under a 30° camera
// roll), ends at the deformation its target was recorded at, and its
// deformation Jacobian ∂η/∂x changes by at least 50 % (relative Frobenius)
// from start to target, measured by an oracle twin of the task (the same
// pipeline with sim.oracle, the exact Jacobian, as its estimator).
// The plate tasks also converge with 0.5 px noise; plate_edge_lift at 4E
// too, and its material matters: 4E moves the dot clearly at the same
// gripper pose.
#include "host_task_run.hpp"

#include <doctest/doctest.h>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include <Eigen/Dense>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

const std::string kOut = std::string(SOFTSERVO_BINARY_DIR) + "/test_shape_tasks";

nlohmann::json run(const std::string& config, const std::string& name, const std::string& sets = "") {
  return simtest::run_task(config, kOut + "/" + name, sets + " --quiet");
}

// The task with its [estimator] replaced by the exact-Jacobian oracle
// (recomputed every 10 cycles: the Jacobian varies slowly, finite
// differences of the FEM solve are costly).
std::string oracle_twin(const std::string& config, const std::string& name) {
  auto cfg = toml::parse_file(config);
  cfg.insert_or_assign("estimator", toml::table{{"plugin", "sim.oracle"}, {"every", 10}});
  std::filesystem::create_directories(kOut);
  const std::string path = kOut + "/" + name + ".toml";
  std::ofstream(path) << cfg << "\n";
  return path;
}

// log.csv as rows of named columns.
std::vector<std::map<std::string, double>> read_log(const std::string& dir) {
  std::ifstream f(dir + "/log.csv");
  std::string line;
  std::getline(f, line);
  std::vector<std::string> names;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) names.push_back(line);
  std::vector<std::map<std::string, double>> rows;
  while (std::getline(f, line)) {
    std::map<std::string, double> row;
    std::stringstream ss(line);
    std::string cell;
    for (std::size_t i = 0; i < names.size() && std::getline(ss, cell, ','); ++i)
      row[names[i]] = std::strtod(cell.c_str(), nullptr);
    rows.push_back(std::move(row));
  }
  return rows;
}

Eigen::Matrix2d jacobian(const std::map<std::string, double>& row) {
  Eigen::Matrix2d A;
  A << row.at("A00"), row.at("A01"), row.at("A10"), row.at("A11");
  return A;
}

}  // namespace

TEST_CASE("configs/shape/beam_s_bend.toml converges (roll 0 and 30), at its recorded pose, and its Jacobian changes by >= 50 %") {
  const std::string config = std::string(SOFTSERVO_SOURCE_DIR) + "/configs/shape/beam_s_bend.toml";
  const auto s = run(config, "beam_s_bend");
  std::printf("beam_s_bend: converged=%d converge_time=%s final_error_norm=%.4f wall=%.2fs\n",
              s.value("converged", false), s["converge_time_s"].dump().c_str(), s.value("final_error_norm", -1.0),
              s.value("wall_time_s", -1.0));
  CHECK(s.value("converged", false));
  // The target was recorded at x* = x(0) + [-20, +50] mm (the config's
  // comments): the run ends there, not at another pose with the same shape.
  const auto log = read_log(kOut + "/beam_s_bend");
  REQUIRE(log.size() > 1);
  const double dx = log.back().at("x0") - log.front().at("x0"), dz = log.back().at("x1") - log.front().at("x1");
  std::printf("beam_s_bend: x(end) - x(0) = [%.2f, %.2f] mm\n", 1e3 * dx, 1e3 * dz);
  CHECK(std::abs(dx - (-0.020)) < 0.002);
  CHECK(std::abs(dz - 0.050) < 0.002);

  const auto o = run(oracle_twin(config, "beam_s_bend_oracle"), "beam_s_bend_oracle");
  CHECK(o.value("converged", false));
  const auto olog = read_log(kOut + "/beam_s_bend_oracle");
  // J(start): the first cycle with the oracle's Jacobian (the robot is held
  // until then); J(target): the last cycle, converged at the target.
  const std::map<std::string, double>* first = nullptr;
  for (const auto& row : olog)
    if (row.at("estimator.oracle_ok") == 1.0) {
      first = &row;
      break;
    }
  REQUIRE(first);
  const Eigen::Matrix2d J0 = jacobian(*first), J1 = jacobian(olog.back());
  const double change = (J1 - J0).norm() / J0.norm();
  std::printf("beam_s_bend: ||J(target) - J(start)||_F / ||J(start)||_F = %.1f %%\n", 100 * change);
  CHECK(change >= 0.5);

  // Issue 16's check: also under the paper's uncertain (rolled) camera.
  const auto r = run(config, "beam_s_bend_roll30", "--set world.camera.roll_deg=30");
  std::printf("beam_s_bend roll 30: converged=%d converge_time=%s\n", r.value("converged", false),
              r["converge_time_s"].dump().c_str());
  CHECK(r.value("converged", false));
}

namespace {

// The fixed-velocity probe of scripts/find_target.sh: the broyden
// estimator's initialisation phase holding v for T seconds, the run stopped
// at T. Returns the last log row (x(T), η(T)).
std::map<std::string, double> probe(const std::string& config, const std::string& name, const std::string& v, double T,
                                    const std::string& sets = "") {
  const std::string t = std::to_string(T);
  const auto s = simtest::run_task(config, kOut + "/" + name,
                     sets + " --quiet --set estimator.explore='\"slow_motion\"' --set estimator.explore_frequency=0"
                            " --set 'estimator.v_slow=" + v + "' --set estimator.small_error=1e-12"
                            " --set estimator.explore_timeout=" + t + " --set task.duration=" + t +
                            " --set safety.max_condition=1e300",
                     false);
  CHECK(s.value("stop_reason", std::string()) == "timeout");
  const auto log = read_log(kOut + "/" + name);
  REQUIRE(!log.empty());
  return log.back();
}

// The relative Frobenius change of ∂η/∂x from start to target, measured by
// the task's oracle twin (which must converge too); prints ∂v/∂z at both.
double oracle_jacobian_change(const std::string& config, const std::string& name) {
  const auto o = run(oracle_twin(config, name + "_oracle"), name + "_oracle");
  CHECK(o.value("converged", false));
  const auto olog = read_log(kOut + "/" + name + "_oracle");
  const std::map<std::string, double>* first = nullptr;
  for (const auto& row : olog)
    if (row.at("estimator.oracle_ok") == 1.0) {
      first = &row;
      break;
    }
  REQUIRE(first);
  const Eigen::Matrix2d J0 = jacobian(*first), J1 = jacobian(olog.back());
  const double change = (J1 - J0).norm() / J0.norm();
  std::printf("%s: ||J(target) - J(start)||_F / ||J(start)||_F = %.1f %% (dv/dz %.0f -> %.0f px/m)\n", name.c_str(),
              100 * change, J0(1, 1), J1(1, 1));
  return change;
}

// Runs the task, checks it converges at x(0) + dx (within 2 mm per axis).
void check_converges_at(const std::string& config, const std::string& name, const Eigen::Vector2d& dx) {
  const auto s = run(config, name);
  std::printf("%s: converged=%d converge_time=%s final_error_norm=%.3f wall=%.2fs\n", name.c_str(),
              s.value("converged", false), s["converge_time_s"].dump().c_str(), s.value("final_error_norm", -1.0),
              s.value("wall_time_s", -1.0));
  CHECK(s.value("converged", false));
  const auto log = read_log(kOut + "/" + name);
  REQUIRE(log.size() > 1);
  const Eigen::Vector2d moved(log.back().at("x0") - log.front().at("x0"), log.back().at("x1") - log.front().at("x1"));
  std::printf("%s: x(end) - x(0) = [%.2f, %.2f] mm\n", name.c_str(), 1e3 * moved[0], 1e3 * moved[1]);
  CHECK((moved - dx).cwiseAbs().maxCoeff() < 0.002);
}

// The task converges with each of the --set variations.
void check_converges_with(const std::string& config, const std::string& name, std::initializer_list<const char*> sets) {
  for (const char* set : sets) {
    const std::string variant = name + "_" + (std::string(set).substr(std::string(set).rfind('.') + 1));
    const auto r = run(config, variant, std::string("--set ") + set);
    std::printf("%s %s: converged=%d converge_time=%s\n", name.c_str(), set, r.value("converged", false),
                r["converge_time_s"].dump().c_str());
    CHECK(r.value("converged", false));
  }
}

std::vector<double> config_target(const std::string& config) {
  const auto cfg = toml::parse_file(config);
  std::vector<double> t;
  for (const auto& v : *cfg["features"].as_array()->front().as_table()->get("target")->as_array())
    t.push_back(v.value<double>().value());
  return t;
}

}  // namespace

TEST_CASE("configs/shape/plate_edge_lift.toml converges (roll 30, noise 0.5 px, 4E too), its Jacobian changes by >= 50 %, and 4E moves the dot clearly") {
  const std::string config = std::string(SOFTSERVO_SOURCE_DIR) + "/configs/shape/plate_edge_lift.toml";
  // The target was recorded at x* = x(0) + [+10, +45] mm (the config's
  // header): the run ends there.
  check_converges_at(config, "plate_edge_lift", {0.010, 0.045});
  CHECK(oracle_jacobian_change(config, "plate_edge_lift") >= 0.5);
  check_converges_with(config, "plate_edge_lift",
                       {"world.camera.roll_deg=30", "world.camera.noise_px=0.5", "world.object.young_modulus=8e5"});

  // A material that matters (issue 16, item 5): at the same gripper pose
  // (the target's probe) the stiffer sheet peels off over a longer length,
  // which moves the dot by many times the task's 1 px tolerance. The probe
  // at E reproduces the recorded target.
  const auto at_E = probe(config, "plate_edge_lift_probe_E", "[0.0005, 0.00225]", 20);
  const auto at_4E = probe(config, "plate_edge_lift_probe_4E", "[0.0005, 0.00225]", 20,
                           "--set world.object.young_modulus=8e5");
  const auto target = config_target(config);
  REQUIRE(target.size() == 2);
  CHECK(std::hypot(at_E.at("eta0") - target[0], at_E.at("eta1") - target[1]) < 0.05);
  CHECK(at_E.at("x0") == doctest::Approx(at_4E.at("x0")).epsilon(1e-9));
  CHECK(at_E.at("x1") == doctest::Approx(at_4E.at("x1")).epsilon(1e-9));
  const double moved = std::hypot(at_4E.at("eta0") - at_E.at("eta0"), at_4E.at("eta1") - at_E.at("eta1"));
  std::printf("plate_edge_lift: E -> 4E at the target pose moves the dot by %.1f px\n", moved);
  CHECK(moved > 10.0);
}

TEST_CASE("configs/shape/plate_corner_lift.toml converges (roll 30, noise 0.5 px) at its recorded pose, and its Jacobian changes by >= 50 %") {
  const std::string config = std::string(SOFTSERVO_SOURCE_DIR) + "/configs/shape/plate_corner_lift.toml";
  // Recorded at x* = x(0) + [+10, +60] mm (the config's header).
  check_converges_at(config, "plate_corner_lift", {0.010, 0.060});
  CHECK(oracle_jacobian_change(config, "plate_corner_lift") >= 0.5);
  check_converges_with(config, "plate_corner_lift", {"world.camera.roll_deg=30", "world.camera.noise_px=0.5"});
}
