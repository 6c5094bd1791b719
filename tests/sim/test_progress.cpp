// Control that notices when it makes no progress, estimators that keep
// learning under noise, and the command bound from the test motions' speed,
// end to end through the host program in virtual time:
//   * a frozen wrong estimate (`fixed`, one wrong sign) ends in the fault
//     "no progress" with the robots held and a complete log;
//   * noisy runs of the shipped tasks converge: fig15a and beam_two_grippers
//     at 2 px, beam_s_bend at 1 px over 12 seeds (a provisional Â(0),
//     initialisation_phase.hpp, measured again), rls and sliding_window on
//     beam_s_bend at 0.5 px (what does not yet is at the end);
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

TEST_CASE("fig15a and beam_two_grippers at 2 px, seeds 1 and 2, converge (and rls at 0.5 px, seed 2)") {
  // fig15a seed 1 and beam_two_grippers seed 1 failed on the parent commit (a marker left the view).
  CHECK(run(kConfigs + "paper/fig15a.toml", "fig15a_2px_1", "--set world.camera.noise_px=2 --set task.duration=60")
            .value("converged", false));
  CHECK(run(kConfigs + "paper/fig15a.toml", "fig15a_2px_2",
            "--set world.camera.noise_px=2 --set task.duration=60 --set task.seed=2")
            .value("converged", false));
  CHECK(run(kConfigs + "shape/beam_two_grippers.toml", "beam_two_grippers_2px_1",
            "--set world.camera.noise_px=2 --set task.duration=60")
            .value("converged", false));
  // Seed 2 "converged" in 13.6 s only because its x+ gripper could not follow: the test motions' Â (wrong
  // sign of det) sent x₁ out at 0.1 m/s, and the arm, at full stretch from ~2.8 s on, fell 358 mm behind its
  // command until the law turned back (sim.arm now stops there, max_lag). With the arm placed within reach
  // (the config's base) and the provisional Â measured again 3 test steps on, it converges.
  CHECK(run(kConfigs + "shape/beam_two_grippers.toml", "beam_two_grippers_2px_2",
            "--set world.camera.noise_px=2 --set task.duration=60 --set task.seed=2")
            .value("converged", false));
  const std::string rls = variant("shape/beam_s_bend.toml", "beam_s_bend_rls", [](toml::table& t) {
    auto* e = t["estimator"].as_table();
    e->insert_or_assign("plugin", "rls");
    e->erase("gain");  // Broyden's Γ
  });
  CHECK(run(rls, "rls_05px_2", "--set world.camera.noise_px=0.5 --set task.duration=60 --set task.seed=2")
            .value("converged", false));
}

TEST_CASE("beam_s_bend at 0.5 px, seed 1: rls and sliding_window converge") {
  // rls dropped every secant below the dead zone and took 39.3 s (it then took w of its step,
  // rls_estimator.cpp: 21.7 s). sliding_window lifted the end onto its box (z 0.37 m) at 24.8 s. Both had
  // an Â(0) whose push column was below the noise (SNR 0.75): provisional, measured again 3 test steps on
  // (rls 55.1 s, with a relearn of the progress monitor between; sliding_window 28.0 s).
  for (const std::string kind : {"rls", "sliding_window"}) {
    CAPTURE(kind);
    const std::string cfg = variant("shape/beam_s_bend.toml", "beam_s_bend_" + kind, [&](toml::table& t) {
      auto* e = t["estimator"].as_table();
      e->insert_or_assign("plugin", kind);
      e->erase("gain");  // Broyden's Γ
    });
    CHECK(
        run(cfg, kind + "_05px_1", "--set world.camera.noise_px=0.5 --set task.duration=90").value("converged", false));
  }
}

TEST_CASE("beam_s_bend at 1 px, seeds 1-12, converge: a provisional Â(0) is measured again 3 test steps on") {
  // At rest the straight beam is about to buckle and answers the push evenly: the push column of Â (~[0.33,
  // -0.14] per m, 30° from the lift column's line) is below the noise of a ±6 mm central difference (σ ≈ 0.3 per
  // entry), and Â(0) had the wrong sign of det in seeds 3, 8, 11 and 12: each drove the grasped end out
  // (beyond the arm's reach, or onto the box with the arm within it). Every seed's push column is provisional
  // (SNR < 3), and the test motions run again where the beam is bent.
  const std::string cfg = kConfigs + "shape/beam_s_bend.toml";
  for (int seed = 1; seed <= 12; ++seed) {
    CAPTURE(seed);
    const std::string name = "beam_s_bend_1px_" + std::to_string(seed);
    const auto s =
        run(cfg, name, "--set world.camera.noise_px=1 --set task.duration=60 --set task.seed=" + std::to_string(seed));
    CHECK(s.value("converged", false));
    // The first hand-over's Â was provisional, and it was measured again (the log's exploring 1 → 0 → 1).
    softservo::csv::Reader r(kOut + "/" + name + "/log.csv");
    REQUIRE(r.next());
    const std::vector<std::string> header = r.strings();
    const auto column = [&](const char* n) {
      return static_cast<std::size_t>(std::find(header.begin(), header.end(), n) - header.begin());
    };
    const std::size_t exploring = column("estimator.exploring"), provisional = column("estimator.provisional");
    REQUIRE(provisional < header.size());
    int changes = 0;
    bool provisional_at_handover = false;
    std::string last = "1";
    while (r.next()) {
      const std::vector<std::string> row = r.strings();
      if (row[exploring] != last) {
        if (changes == 0) provisional_at_handover = row[provisional] == "1";
        ++changes;
        last = row[exploring];
      }
    }
    CHECK(provisional_at_handover);
    CHECK(changes >= 2);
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

// Not converging yet, and not asserted here: none of the cases the issue named. fig15a at 2 px,
// seed 4, times out at 60 s, as it did before; with relearn_steps = 3 (off in fig15a.toml) too: each of its
// test motions leaves a column at SNR 0.05-0.8, so a second look does not resolve it.
