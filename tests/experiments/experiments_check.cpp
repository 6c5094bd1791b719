// The paper's experiments (Section V), re-run in simulation: each test case
// runs one pipeline of configs/paper through the `softservo` binary (virtual
// clock, full vision loop: rendered images, Lucas–Kanade) and checks its
// outputs; ctest runs every case as its own entry (tests/experiments/
// CMakeLists.txt), so they run in parallel. The comparison case reads the
// outputs its fixtures left in <build>/experiments/.
//
// What is asserted, per run: exit code 0, converged, and the final pose is
// the one the target was recorded at (x* − x(0) from the config's comment,
// within 1.5 mm / 0.02 rad: the target was physically reachable and the run
// found it, not another pose with the same image). Claims of the paper:
//   * B1 converges after its initialisation phase (phase column 0 then 1,
//     the error at hand-over still far from the target);
//   * the estimated flow z = Â ẋ tracks the measured flow (Fig. 9):
//     normalised RMS error of their 0.1 s means over the control phase below
//     kFlowBound (see framework/src/report/metrics.hpp);
//   * Fig. 10: B2's image-space path (control phase) is shorter than HW2's,
//     and the roll, not the lattice model, lengthens HW2's (HW1 is direct).
#include "report/metrics.hpp"
#include "report/run_data.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

using namespace softservo::host;

namespace {

constexpr double kFlowBound = 0.3;  // flow NRMSE bound (Fig. 9's claim as a number)

std::string out_dir(const std::string& name) { return std::string(SOFTSERVO_BINARY_DIR) + "/experiments/" + name; }
std::string config_path(const std::string& name) {
  return std::string(SOFTSERVO_SOURCE_DIR) + "/configs/paper/" + name + ".toml";
}

int shell(const std::string& cmd) {
  MESSAGE(cmd);
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Runs configs/paper/<name>.toml into <build>/experiments/<label> (label:
// the name unless given) with `extra` arguments.
RunData run(const std::string& name, const std::string& extra = "", const std::string& label = "") {
  const std::string dir = out_dir(label.empty() ? name : label);
  std::filesystem::remove_all(dir);
  const int rc =
      shell(std::string("'") + SOFTSERVO_EXE + "' run '" + config_path(name) + "' --quiet --out '" + dir + "'" + extra);
  CHECK_MESSAGE(rc == 0, name << ": softservo run exited with " << rc << " (0 = converged)");
  REQUIRE(std::filesystem::exists(dir + "/log.csv"));
  RunData r = load_run(dir);
  MESSAGE(name << ": " << r.stop_reason << " at " << r.time << " s (virtual), wall " << r.wall_time << " s");
  CHECK(r.converged);
  return r;
}

// The final pose is x(0) + delta (the pose the target was recorded at).
void check_pose(const RunData& r, const std::vector<double>& delta) {
  REQUIRE(r.size(LogGroup::x) == static_cast<int>(delta.size()));
  for (std::size_t i = 0; i < delta.size(); ++i) {
    const auto& x = r.col(LogGroup::x, static_cast<int>(i));
    const double moved = x.back() - x.front();
    const double tol = std::abs(delta[i]) > 0.05 ? 0.02 : 0.0015;  // rad for the stage, m for the arm
    CHECK_MESSAGE(std::abs(moved - delta[i]) < tol,
                  r.name << ": x" << i << " moved " << moved << ", the target was recorded at " << delta[i]);
  }
}

const std::vector<double> kFig08Delta{0.020, 0.016};               // m: gripper y, x
const std::vector<double> kFig11Delta{0.010, 0.012, 0.015};        // m: x, y, z
const std::vector<double> kFig15Delta{0.008, 0.010, 0.012, 0.15};  // m, m, m, rad

}  // namespace

TEST_CASE("fig08_ls_identify") {
  // The offline identification (eqs. 5-8) of fig08_ls, from scratch.
  std::filesystem::create_directories(out_dir(""));
  const std::string file = out_dir("fig08_ls.params.toml");
  std::filesystem::remove(file);
  const int rc =
      shell(std::string("'") + SOFTSERVO_EXE + "' identify '" + config_path("fig08_ls") + "' --out '" + file + "'");
  CHECK(rc == 0);
  CHECK(std::filesystem::exists(file));
}

TEST_CASE("fig08_ls") {
  const RunData r = run("fig08_ls", " --set 'estimator.file=\"" + out_dir("fig08_ls.params.toml") + "\"'");
  check_pose(r, kFig08Delta);
}

TEST_CASE("fig08_b1") {
  const RunData r = run("fig08_b1");
  check_pose(r, kFig08Delta);
  const RunMetrics m = compute_metrics(r);
  MESSAGE("B1: initialisation " << m.init_time << " s, ‖Δη‖ " << m.initial_error << " -> " << m.error_at_init_end
                                << " px at hand-over, converged at " << m.converge_time << " s");
  // The initialisation phase comes first and only once ...
  const auto& phase = r.col(LogGroup::phase);
  REQUIRE(phase.size() > 2);
  CHECK(phase.front() == 0.0);
  bool seen_control = false, back_to_init = false;
  for (double p : phase) {
    seen_control = seen_control || p == 1.0;
    back_to_init = back_to_init || (seen_control && p == 0.0);
  }
  CHECK(seen_control);
  CHECK_FALSE(back_to_init);
  // ... it ends by its flow criterion, not by its timeout (30 s) ...
  CHECK(m.init_time > 0.5);
  CHECK(m.init_time < 29.0);
  // ... with the point still far from its target: the law, not the
  // exploration, brings it there, after the hand-over.
  CHECK(m.error_at_init_end > 0.5 * m.initial_error);
  CHECK(m.converge_time > m.init_end);
}

TEST_CASE("fig08_b1_noisy") {
  // 1 px of noise on every tracked point: B1's flow criterion, judged on
  // the averaged flow error above its noise floor, still ends the
  // initialisation (before: it ran to its 30 s timeout at 0.5 px already).
  const RunData r = run("fig08_b1", " --set world.camera.noise_px=1.0", "fig08_b1_noisy");
  const RunMetrics m = compute_metrics(r);
  MESSAGE("B1 at 1 px: initialisation " << m.init_time << " s, converged at " << m.converge_time << " s");
  CHECK(m.init_time > 0.5);
  CHECK(m.init_time < 29.0);
  CHECK(m.error_at_init_end > 0.5 * m.initial_error);
  check_pose(r, kFig08Delta);
}

TEST_CASE("fig08_b2") {
  const RunData r = run("fig08_b2");
  check_pose(r, kFig08Delta);
  const RunMetrics m = compute_metrics(r);
  MESSAGE("B2: flow NRMSE " << m.flow_nrmse << " (bound " << kFlowBound << "), error-plane path ratio "
                            << m.error_path / m.error_chord);
  CHECK(m.flow_nrmse >= 0.0);
  CHECK(m.flow_nrmse < kFlowBound);
  CHECK(m.error_path / m.error_chord < 1.10);  // smooth and direct
}

TEST_CASE("fig10_b2") {
  const RunData r = run("fig10_b2");
  check_pose(r, kFig08Delta);
  const RunMetrics m = compute_metrics(r);
  CHECK(m.flow_nrmse >= 0.0);
  CHECK(m.flow_nrmse < kFlowBound);
}

TEST_CASE("fig10_hw1") { check_pose(run("fig10_hw1"), kFig08Delta); }

TEST_CASE("fig10_hw2") { check_pose(run("fig10_hw2"), kFig08Delta); }

TEST_CASE("fig10_compare") {
  for (const char* n : {"fig10_b2", "fig10_hw1", "fig10_hw2"})
    REQUIRE_MESSAGE(std::filesystem::exists(out_dir(n) + "/summary.json"), n << " has not run (ctest fixtures)");
  const RunMetrics b2 = compute_metrics(load_run(out_dir("fig10_b2")));
  const RunMetrics hw1 = compute_metrics(load_run(out_dir("fig10_hw1")));
  const RunMetrics hw2 = compute_metrics(load_run(out_dir("fig10_hw2")));
  REQUIRE(b2.error_chord > 0);
  REQUIRE(hw1.error_chord > 0);
  REQUIRE(hw2.error_chord > 0);
  const double rb2 = b2.error_path / b2.error_chord, rhw1 = hw1.error_path / hw1.error_chord,
               rhw2 = hw2.error_path / hw2.error_chord;
  MESSAGE("image-space path (control phase), px: B2 " << b2.error_path << " (ratio " << rb2 << "), HW1 "
                                                      << hw1.error_path << " (" << rhw1 << "), HW2 " << hw2.error_path
                                                      << " (" << rhw2 << ")");
  CHECK(b2.converged);
  CHECK(hw2.converged);
  // B2 and HW2 start from the same image (same pose, same rolled camera) and
  // go to the same target: B2's path is shorter, by a margin.
  CHECK(std::abs(b2.error_chord - hw2.error_chord) < 0.1 * hw2.error_chord);
  CHECK(b2.error_path < 0.95 * hw2.error_path);
  CHECK(rb2 < 1.06);
  CHECK(rhw2 > 1.08);
  CHECK(rhw2 > rhw1 + 0.05);  // the roll, not the spring model, bends HW2
}

TEST_CASE("fig11a") { check_pose(run("fig11a"), kFig11Delta); }

TEST_CASE("fig11b") { check_pose(run("fig11b"), kFig11Delta); }

TEST_CASE("fig15a") { check_pose(run("fig15a"), kFig15Delta); }

TEST_CASE("fig15b") { check_pose(run("fig15b"), kFig15Delta); }
