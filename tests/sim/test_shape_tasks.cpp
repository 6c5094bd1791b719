// The configs/shape tasks end to end through the host:
// each converges with Broyden and robust passivity (also under a 30° camera
// roll and 0.5 px of image noise), ends at the deformation its target was
// recorded at, and its deformation Jacobian ∂η/∂x changes by at least 50 %
// (relative Frobenius) from start to target, measured by an oracle twin of
// the task (the same pipeline with sim.oracle, the exact Jacobian, as its
// estimator). The plate on the table is also a material that matters:
// at the same gripper pose a 4× stiffer sheet moves the dot by
// many times the task's tolerance, and the task still converges at 4E.
#include "host_task_run.hpp"
#include "printed_run.hpp"
#include "shape_task_log.hpp"

#include <doctest/doctest.h>

#include <toml++/toml.h>
#include <nlohmann/json.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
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

// Runs configs/shape/<name>.toml and checks what the file's header states:
// it converges at the pose its target was recorded at, x(0) + `recorded`
// (m), within 2 mm, also under a 30° camera roll and 0.5 px of noise (and
// with each `also_converges_with` --set); and the oracle twin's Jacobian
// changes by >= 50 % from start to target.
void check_shape_task(const std::string& name, const Eigen::VectorXd& recorded,
                      const std::vector<std::string>& also_converges_with = {}) {
  const std::string config = std::string(SOFTSERVO_SOURCE_DIR) + "/configs/shape/" + name + ".toml";
  const auto s = run(config, name);
  simtest::print_outcome(name, s);
  CHECK(s.value("converged", false));
  // The run ends at the recorded pose, not at another pose with the same shape.
  const auto log = simtest::read_log(kOut + "/" + name);
  REQUIRE(log.size() > 1);
  const Eigen::VectorXd moved = simtest::robot_x(log.back()) - simtest::robot_x(log.front());
  REQUIRE(moved.size() == recorded.size());
  const Eigen::VectorXd mm = 1e3 * moved;
  std::printf("%s: x(end) - x(0) = [", name.c_str());
  for (Eigen::Index j = 0; j < mm.size(); ++j) std::printf("%s%.2f", j ? ", " : "", mm(j));
  std::printf("] mm, robot path %.1f mm\n", 1e3 * simtest::path_length(log));
  CHECK((moved - recorded).cwiseAbs().maxCoeff() < 0.002);

  const auto o = run(oracle_twin(config, name + "_oracle"), name + "_oracle");
  CHECK(o.value("converged", false));
  const auto olog = simtest::read_log(kOut + "/" + name + "_oracle");
  // J(start): the first cycle with the oracle's Jacobian (the robot is held
  // until then); J(target): the last cycle, converged at the target.
  const simtest::LogRow* first = nullptr;
  for (const auto& row : olog)
    if (row.at("estimator.oracle_ok") == 1.0) {
      first = &row;
      break;
    }
  REQUIRE(first);
  const Eigen::MatrixXd J0 = simtest::jacobian(*first), J1 = simtest::jacobian(olog.back());
  REQUIRE(J0.rows() == recorded.size());
  REQUIRE(J0.cols() == recorded.size());
  const double change = (J1 - J0).norm() / J0.norm();
  std::printf("%s: ||J(target) - J(start)||_F / ||J(start)||_F = %.1f %%\n", name.c_str(), 100 * change);
  CHECK(change >= 0.5);

  // Also under the paper's uncertain (rolled) camera and
  // with image noise (converged by the noise-aware rule, docs/user-guide.md).
  const auto r = run(config, name + "_roll30", "--set world.camera.roll_deg=30");
  simtest::print_outcome(name + " roll 30", r);
  CHECK(r.value("converged", false));
  const auto n = run(config, name + "_noise05", "--set world.camera.noise_px=0.5");
  simtest::print_outcome(name + " noise 0.5 px", n);
  CHECK(n.value("converged", false));
  for (std::size_t k = 0; k < also_converges_with.size(); ++k) {
    const auto v = run(config, name + "_also" + std::to_string(k), "--set " + also_converges_with[k]);
    simtest::print_outcome(name + " " + also_converges_with[k], v);
    CHECK(v.value("converged", false));
  }
}

// scripts/find_target.sh itself (one list of probe overrides): the broyden
// estimator's initialisation phase holding v for T seconds, the run stopped
// at T. Returns x(T) and eta(T) as the script prints them.
struct Probe {
  std::vector<double> x, eta;
};
Probe probe(const std::string& config, const std::string& name, const std::string& v, double T,
            const std::string& sets = "") {
  std::filesystem::create_directories(kOut);
  const std::string cmd = "FPS=30 bash '" + std::string(SOFTSERVO_SOURCE_DIR) + "/scripts/find_target.sh' '" + config +
                          "' '" + v + "' " + std::to_string(T) + " '" + SOFTSERVO_BINARY_DIR + "' " + sets;
  const std::string text = simtest::printed_by(cmd, kOut + "/" + name + ".txt");
  return {simtest::printed_vector(text, "x(T)"), simtest::printed_vector(text, "eta(T)")};
}

// The first feature's target, as the config file states it.
std::vector<double> config_target(const std::string& config) {
  const auto cfg = toml::parse_file(config);
  std::vector<double> t;
  for (const auto& v : *cfg["features"].as_array()->front().as_table()->get("target")->as_array())
    t.push_back(v.value<double>().value());
  return t;
}

}  // namespace

TEST_CASE(
    "configs/shape/beam_s_bend.toml: converges (roll 30, noise 0.5 px too), at its recorded pose; Jacobian change >= "
    "50 %") {
  // Recorded at x* = x(0) + [-20, +50] mm (the config's header).
  check_shape_task("beam_s_bend", Eigen::Vector2d(-0.020, 0.050));
}

TEST_CASE(
    "configs/shape/beam_two_grippers.toml: converges (roll 30, noise 0.5 px too), at its recorded pose; Jacobian "
    "change >= 50 %") {
  // Recorded at x* = x(0) + [-30, -40] mm (the config's header).
  check_shape_task("beam_two_grippers", Eigen::Vector2d(-0.030, -0.040));
}

TEST_CASE(
    "configs/shape/plate_edge_lift.toml: converges (roll 30, noise 0.5 px, 4E too), at its recorded pose; Jacobian "
    "change >= 50 %; 4E moves the dot clearly") {
  // Recorded at x* = x(0) + [+10, +45] mm (the config's header).
  check_shape_task("plate_edge_lift", Eigen::Vector2d(0.010, 0.045), {"world.object.young_modulus=8e5"});

  // A material that matters: at the same gripper pose
  // (the target's probe) the stiffer sheet peels off over a longer length,
  // which moves the dot by many times the task's 1 px tolerance. The probe
  // at E reproduces the recorded target.
  const std::string config = std::string(SOFTSERVO_SOURCE_DIR) + "/configs/shape/plate_edge_lift.toml";
  const auto at_E = probe(config, "plate_edge_lift_probe_E", "[0.0005, 0.00225]", 20);
  const auto at_4E =
      probe(config, "plate_edge_lift_probe_4E", "[0.0005, 0.00225]", 20, "--set world.object.young_modulus=8e5");
  const auto target = config_target(config);
  REQUIRE(target.size() == 2);
  REQUIRE(at_E.eta.size() == 2);
  REQUIRE(at_4E.eta.size() == 2);
  CHECK(std::hypot(at_E.eta[0] - target[0], at_E.eta[1] - target[1]) < 0.05);
  CHECK(at_E.x == at_4E.x);  // the same gripper pose (as printed, 6 digits)
  const double moved = std::hypot(at_4E.eta[0] - at_E.eta[0], at_4E.eta[1] - at_E.eta[1]);
  std::printf("plate_edge_lift: E -> 4E at the target pose moves the dot by %.1f px\n", moved);
  CHECK(moved > 10.0);
}

TEST_CASE(
    "configs/shape/plate_corner_lift.toml: converges (roll 30, noise 0.5 px too), at its recorded pose; Jacobian "
    "change >= 50 %") {
  // Recorded at x* = x(0) + [+10, +60] mm (the config's header).
  check_shape_task("plate_corner_lift", Eigen::Vector2d(0.010, 0.060));
}
