// The checks every configs/shape/contour_*.toml task passes (m > n: more
// feature values than robot axes), through the host program as a user runs
// it: the task converges with Broyden at the pose its target was recorded
// at; it converges under 0.5 px of image noise for several seeds; and with
// the camera rolled by 30° it converges to a target recorded by that rolled
// camera with `softservo find-target` (an image target of m > n values is
// reachable only under the camera that recorded it: the rolled camera sees
// every outline turned, which the robots' n axes cannot turn back).
#pragma once

#include "host_task_run.hpp"
#include "printed_run.hpp"
#include "shape_task_log.hpp"

#include <doctest/doctest.h>

#include <toml++/toml.h>
#include <nlohmann/json.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace contour_task {

inline std::string out_dir() { return std::string(SOFTSERVO_BINARY_DIR) + "/test_contour_shape_tasks"; }

inline std::string config_path(const std::string& name) {
  return std::string(SOFTSERVO_SOURCE_DIR) + "/configs/shape/" + name + ".toml";
}

// x(end) − x(0) of a run, m; and its last Â is m × n (m > n), finite.
inline Eigen::VectorXd moved(const std::string& dir) {
  const auto log = simtest::read_log(dir);
  REQUIRE(log.size() > 1);
  const Eigen::VectorXd x0 = simtest::robot_x(log.front()), x1 = simtest::robot_x(log.back());
  const Eigen::MatrixXd A = simtest::jacobian(log.back());
  const auto summary = nlohmann::json::parse(std::ifstream(dir + "/summary.json"));
  CHECK(A.rows() == summary.value("m", -1));
  CHECK(A.cols() == x0.size());
  CHECK(A.rows() > A.cols());
  CHECK(A.allFinite());
  return x1 - x0;
}

// Runs the task with `sets`, checks it converged and ended within 2 mm of
// x(0) + recorded; returns its summary.
inline nlohmann::json converges_at(const std::string& name, const std::string& tag, const std::string& sets,
                                   const Eigen::VectorXd& recorded) {
  const std::string dir = out_dir() + "/" + name + tag;
  const auto s = simtest::run_task(config_path(name), dir, sets + " --quiet");
  simtest::print_outcome(name + tag, s);
  CHECK_MESSAGE(s.value("converged", false), name << tag << " did not converge: " << s["stop_reason"]);
  const Eigen::VectorXd d = moved(dir);
  REQUIRE(d.size() == recorded.size());
  std::printf("%s: x(end) - x(0) - recorded = [", (name + tag).c_str());
  for (Eigen::Index j = 0; j < d.size(); ++j) std::printf("%s%.2f", j ? ", " : "", 1e3 * (d(j) - recorded(j)));
  std::printf("] mm\n");
  CHECK((d - recorded).cwiseAbs().maxCoeff() < 0.002);
  return s;
}

// `softservo find-target CONFIG V T [sets]`: η(T), the m values it printed.
inline std::vector<double> find_target(const std::string& name, const std::string& velocity, double seconds,
                                       const std::string& sets) {
  std::filesystem::create_directories(out_dir());
  const std::string cmd = "FPS=30 '" + std::string(SOFTSERVO_BINARY_DIR) + "/bin/softservo' find-target '" +
                          config_path(name) + "' '" + velocity + "' " + std::to_string(seconds) + " " + sets;
  return simtest::printed_vector(simtest::printed_by(cmd, out_dir() + "/" + name + "_find_target.txt"), "eta(T)");
}

// `--set 'features[i].target=[...]'` for every block, η cut by the sizes of
// the config's targets.
inline std::string target_sets(const std::string& name, const std::vector<double>& eta) {
  const auto cfg = toml::parse_file(config_path(name));
  std::string sets;
  std::size_t at = 0;
  int i = 0;
  for (const auto& block : *cfg["features"].as_array()) {
    const std::size_t size = block.as_table()->get("target")->as_array()->size();
    REQUIRE(at + size <= eta.size());
    std::string list;
    for (std::size_t j = 0; j < size; ++j) list += (j ? ", " : "") + std::to_string(eta[at + j]);
    sets += " --set 'features[" + std::to_string(i++) + "].target=[" + list + "]'";
    at += size;
  }
  REQUIRE(at == eta.size());
  return sets;
}

// The whole check of one task: recorded at x(0) + recorded (m) by
// `find-target CONFIG velocity seconds` (the config's header).
inline void check(const std::string& name, const Eigen::VectorXd& recorded, const std::string& velocity,
                  double seconds) {
  // The recorded target, as find-target prints it today, is the config's.
  const auto eta = find_target(name, velocity, seconds, "");
  const auto cfg = toml::parse_file(config_path(name));
  std::vector<double> stated;
  for (const auto& block : *cfg["features"].as_array())
    for (const auto& v : *block.as_table()->get("target")->as_array()) stated.push_back(v.value<double>().value());
  REQUIRE(stated.size() == eta.size());
  for (std::size_t i = 0; i < eta.size(); ++i)
    CHECK_MESSAGE(std::abs(eta[i] - stated[i]) <= 1e-4 * std::max(1.0, std::abs(stated[i])), "η*[" << i << "]");

  converges_at(name, "", "", recorded);
  for (int seed = 1; seed <= 3; ++seed)
    converges_at(name, "_noise05_seed" + std::to_string(seed),
                 "--set world.camera.noise_px=0.5 --set task.seed=" + std::to_string(seed), recorded);
  const std::string roll = "--set world.camera.roll_deg=30";
  const auto rolled = find_target(name, velocity, seconds, roll);
  converges_at(name, "_roll30", roll + target_sets(name, rolled), recorded);
}

}  // namespace contour_task
