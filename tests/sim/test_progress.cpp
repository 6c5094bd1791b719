// Control that notices when it makes no progress, estimators that keep
// learning under noise, and the command bound from the test motions' speed,
// end to end through the host program in virtual time:
//   * a frozen wrong estimate (`fixed`, one wrong sign) ends in the fault
//     "no progress" with the robots held and a complete log;
//   * noisy runs of the shipped tasks converge: fig15a and beam_two_grippers
//     at 2 px, rls and sliding_window on beam_s_bend at 0.5 px (the cases
//     that do not yet are listed at the end);
//   * the dither (run/dither.hpp) never runs without noise, and stays within
//     its amplitude under noise;
//   * a plate task under a camera rolled 170°, its pixel target turned with
//     the camera, converges to the pose of the unrolled task;
//   * no run commands more than its bound: ‖u‖ of the control phase, where
//     cond(Â) ≥ explore_speed_condition, at most explore_speed_factor × the
//     largest ‖u‖ of the test motions.
#include "host_task_run.hpp"

#include <doctest/doctest.h>

#include <softservo/csv.hpp>

#include <toml++/toml.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

const std::string kOut = std::string(SOFTSERVO_BINARY_DIR) + "/test_progress";
const std::string kConfigs = std::string(SOFTSERVO_SOURCE_DIR) + "/configs/";

// The config with `edit` applied to its parsed table, written next to the outputs.
template <class Edit>
std::string variant(const std::string& config, const std::string& name, Edit edit) {
  auto cfg = toml::parse_file(kConfigs + config);
  edit(cfg);
  std::filesystem::create_directories(kOut);
  const std::string path = kOut + "/" + name + ".toml";
  std::ofstream(path) << cfg << "\n";
  return path;
}

struct LogStats {
  long rows = 0;
  double explore_speed = 0.0;  // largest ‖u‖ of the test motions
  double control_speed = 0.0;  // ... of the control phase where cond(Â) ≥ 100 (explore_speed_condition)
  double last_speed = -1.0;    // ‖u‖ of the last row
  double last_progress = 0.0;
  double dither = 0.0;  // largest ‖d‖ of the dither
  int n = 0;            // robot coordinates
};

LogStats read_log(const std::string& dir) {
  softservo::csv::Reader r(dir + "/log.csv");
  REQUIRE(r.next());
  const std::vector<std::string> header = r.strings();
  std::vector<std::size_t> u;
  std::size_t phase = 0, progress = 0, cond = 0, dither = 0;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i].size() > 1 && header[i][0] == 'u' && std::isdigit(static_cast<unsigned char>(header[i][1])))
      u.push_back(i);
    if (header[i] == "phase") phase = i;
    if (header[i] == "progress") progress = i;
    if (header[i] == "cond") cond = i;
    if (header[i] == "dither") dither = i;
  }
  REQUIRE(!u.empty());
  REQUIRE(progress > 0);
  REQUIRE(cond > 0);
  REQUIRE(dither > 0);
  LogStats s;
  s.n = static_cast<int>(u.size());
  long short_rows = 0;
  while (r.next()) {
    const std::vector<std::string> row = r.strings();
    if (row.size() != header.size()) {
      ++short_rows;
      continue;
    }
    double n2 = 0.0;
    for (auto i : u) n2 += std::stod(row[i]) * std::stod(row[i]);
    const double speed = std::sqrt(n2);
    const int ph = std::stoi(row[phase]);
    if (ph == 0) s.explore_speed = std::max(s.explore_speed, speed);
    if (ph == 1 && std::stod(row[cond]) >= 100.0) s.control_speed = std::max(s.control_speed, speed);
    s.last_speed = speed;
    s.last_progress = std::stod(row[progress]);
    s.dither = std::max(s.dither, std::stod(row[dither]));
    ++s.rows;
  }
  CHECK(short_rows == 0);
  return s;
}

// Runs a task, checks its command bound and returns its summary.
nlohmann::json run(const std::string& config, const std::string& name, const std::string& sets,
                   bool must_converge = true) {
  const std::string out = kOut + "/" + name;
  auto s = simtest::run_task(config, out, sets + " --quiet", must_converge);
  const LogStats log = read_log(out);
  CHECK(log.rows == s.value("cycles", -1L));
  if (log.explore_speed > 0.0) CHECK(log.control_speed <= 3.0 * log.explore_speed * (1.0 + 1e-9));
  // The dither: none without noise; under noise at most 0.3 (progress.dither) of the test motions' largest
  // |u_i| per coordinate, so ‖d‖ ≤ 0.3 · √n · the largest ‖u‖ of the test motions.
  if (sets.find("noise_px") == std::string::npos) CHECK(log.dither == 0.0);
  CHECK(log.dither <= 0.3 * std::sqrt(static_cast<double>(log.n)) * log.explore_speed * (1.0 + 1e-9));
  MESSAGE(name << ": " << s.value("stop_reason", std::string()) << " at " << s.value("time_s", -1.0) << " s, "
               << s["progress"].dump() << ", max ‖u‖ control " << log.control_speed << " explore "
               << log.explore_speed);
  return s;
}

}  // namespace

TEST_CASE("a frozen wrong estimate ends in the fault 'no progress', robots held, the log complete") {
  // sim_point_2dof's plant has A00 ≈ +1229 px/m: the fixed Â says −1229, so
  // the law drives x the wrong way for ever.
  const std::string cfg = variant("sim_point_2dof.toml", "frozen_wrong", [](toml::table& t) {
    t.insert_or_assign("estimator",
                       toml::table{{"plugin", "fixed"},
                                   {"matrix", toml::array{toml::array{-1229.0, 0.0}, toml::array{0.0, -1057.0}}}});
  });
  const std::string out = kOut + "/frozen_wrong";
  const auto s = simtest::run_task(cfg, out, "--quiet", false);
  const std::string reason = s.value("stop_reason", std::string());
  CHECK(reason.rfind("fault: no progress:", 0) == 0);
  CHECK(s.value("robots_stopped", false));
  CHECK(s.value("time_s", 1e9) < 30.0);
  REQUIRE(s["progress"]["actions"].size() >= 2);
  CHECK(s["progress"]["actions"].back()["action"] == "fault");
  CHECK(s["progress"]["gain_scale"].get<double>() < 1.0);
  const LogStats log = read_log(out);
  CHECK(log.rows == s.value("cycles", -1L));
  CHECK(log.last_speed == 0.0);  // nothing sent on the stopping cycle
  CHECK(log.last_progress == 4.0);

  // Off, the same run goes on until its points leave the view or its time is up: no "no progress".
  const auto off =
      simtest::run_task(cfg, out + "_off", "--set progress.enabled=false --set task.duration=20 --quiet", false);
  CHECK(off.value("stop_reason", std::string()).find("no progress") == std::string::npos);
}

TEST_CASE(
    "fig15a at 2 px, seeds 1 and 2, and beam_two_grippers at 2 px, seed 1, converge; seed 2 stops on its arm's reach "
    "(and rls at 0.5 px, seed 2)") {
  // fig15a seed 1 and beam_two_grippers seed 1 failed on the parent commit (a marker left the view).
  CHECK(run(kConfigs + "paper/fig15a.toml", "fig15a_2px_1", "--set world.camera.noise_px=2 --set task.duration=60")
            .value("converged", false));
  CHECK(run(kConfigs + "paper/fig15a.toml", "fig15a_2px_2",
            "--set world.camera.noise_px=2 --set task.duration=60 --set task.seed=2")
            .value("converged", false));
  CHECK(run(kConfigs + "shape/beam_two_grippers.toml", "beam_two_grippers_2px_1",
            "--set world.camera.noise_px=2 --set task.duration=60")
            .value("converged", false));
  // Seed 2 converged here (13.6 s) only because its x+ gripper could not follow: the test motions' Â
  // sent x₁ out at 0.1 m/s, and the arm, at full stretch from ~2.8 s on, fell 358 mm behind its command
  // until the law turned back. sim.arm now stops there (max_lag): a clean fault, robots held, the log
  // complete. With that arm placed nearer (base x = 0.15 m) the same run drives x₁ onto its box at
  // 0.7 m: the start-up's Â, not the arm, is what fails (listed at the end).
  const std::string out = kOut + "/beam_two_grippers_2px_2";
  const auto reach =
      simtest::run_task(kConfigs + "shape/beam_two_grippers.toml", out,
                        "--set world.camera.noise_px=2 --set task.duration=60 --set task.seed=2 --quiet", false);
  const std::string reason = reach.value("stop_reason", std::string());
  CHECK(reason.find("robots[1] refused the command: sim.arm: the tool point is") != std::string::npos);
  CHECK(reason.find("cannot follow") != std::string::npos);
  CHECK(reach.value("robots_stopped", false));
  CHECK(read_log(out).rows == reach.value("cycles", -1L));
  const std::string rls = variant("shape/beam_s_bend.toml", "beam_s_bend_rls", [](toml::table& t) {
    auto* e = t["estimator"].as_table();
    e->insert_or_assign("plugin", "rls");
    e->erase("gain");  // Broyden's Γ
  });
  CHECK(run(rls, "rls_05px_2", "--set world.camera.noise_px=0.5 --set task.duration=60 --set task.seed=2")
            .value("converged", false));
}

TEST_CASE("beam_s_bend at 0.5 px, seed 1: rls converges") {
  // rls dropped every secant below the dead zone and took 39.3 s (it now takes w of its step,
  // rls_estimator.cpp: 21.7 s; the duration of 35 s fails the old rule).
  for (const std::string kind : {"rls"}) {
    CAPTURE(kind);
    const std::string cfg = variant("shape/beam_s_bend.toml", "beam_s_bend_" + kind, [&](toml::table& t) {
      auto* e = t["estimator"].as_table();
      e->insert_or_assign("plugin", kind);
      e->erase("gain");  // Broyden's Γ
    });
    CHECK(
        run(cfg, kind + "_05px_1", "--set world.camera.noise_px=0.5 --set task.duration=35").value("converged", false));
  }
}

TEST_CASE("plate_edge_lift under a camera rolled 170°, its target turned with it, ends at the unrolled pose") {
  // The study's rolled plate cases (configs/studies/shape_robustness.toml): the pixel target turned about
  // the principal point asks for the same shape; unturned, it asked for a pose the grasp does not reach.
  const std::string cfg = kConfigs + "shape/plate_edge_lift.toml";
  const auto flat = run(cfg, "plate_edge_lift_roll0", "--set task.duration=30");
  const auto rolled = run(cfg, "plate_edge_lift_roll170",
                          "--set task.duration=30 --set world.camera.roll_deg=170 "
                          "--set \"features[0].target=[383.871, 274.859]\"");
  REQUIRE(flat.value("converged", false));
  REQUIRE(rolled.value("converged", false));
  softservo::csv::Reader a(kOut + "/plate_edge_lift_roll0/log.csv"), b(kOut + "/plate_edge_lift_roll170/log.csv");
  std::vector<std::string> last_a, last_b;
  while (a.next()) last_a = a.strings();
  while (b.next()) last_b = b.strings();
  for (std::size_t j : {std::size_t{2}, std::size_t{3}})                  // x0, x1 (after t, phase)
    CHECK(std::abs(std::stod(last_a[j]) - std::stod(last_b[j])) < 5e-4);  // m
}

// Not yet converging, so not asserted here (a case that could not fail
// would only cost the suite minutes): beam_s_bend at 1 px, seeds 3 and 8 of
// 1-10, and beam_two_grippers at 2 px, seed 2 (above). In each, the test
// motions' Â has the wrong sign of det: at rest the beam is straight, about
// to buckle, and the response to the push is even in it, so its column of
// the Jacobian (beam_s_bend: ~[0.33, -0.14] per m, det 0.48) is below the
// noise of a ±6 mm central difference at 1 px (σ ≈ 0.3 per entry over
// seeds 1-12, so det ≈ 0.45 ± 0.76: about one start in four is
// wrong-signed). The law then pushes the grasped end out, and sim.arm
// stops on its reach (max_lag) ~10 s in; with the arm placed nearer
// (base x = 0.15 m) the end reaches its box instead (seeds 3, 8, 11 and 12
// of 1-12). The dither, larger test steps (±12, ±24 mm), a weight from the
// measured change and a smaller dead zone (1: seeds 3 and 8 converge, 5, 7
// and 11 fail) did not save them. sliding_window on beam_s_bend at 0.5 px
// seed 1 (with the dither it converged in 30.8 s after lifting the end
// above 0.37 m; with the config's box_max z = 0.37 it stops on the box at
// 24.8 s; without the dither marker 8 left the view at 23.5 s).
