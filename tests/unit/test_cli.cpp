// The command line as a user meets it: exit codes and messages.
#include "../signal_ready.hpp"
#include "../text_file.hpp"
#include "test_support.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

using softservo::ChildProcess;
using softservo::testing::catches_signal;
using softservo::testing::host_binary;
using softservo::testing::read_text;
using softservo::testing::run_command;
using softservo::testing::source_path;

namespace {
std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/" + name;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path) << text;
  return path;
}
}  // namespace

TEST_CASE("plugins lists the first plugins with kind and version") {
  auto r = run_command(host_binary() + " plugins");
  CHECK(r.exit_code == 0);
  for (const char* line : {"feature     point", "estimator   broyden", "controller  robust_passivity",
                           "robot       mock", "tracker     linear"})
    CHECK_MESSAGE(r.output.find(line) != std::string::npos, line);
}

TEST_CASE("inspect broyden documents the gain") {
  auto r = run_command(host_binary() + " inspect broyden");
  CHECK(r.exit_code == 0);
  const auto at = r.output.find("\n  gain\n");
  REQUIRE(at != std::string::npos);
  const std::string page = r.output.substr(at, 300);
  CHECK(page.find("default: 0.01") != std::string::npos);
  CHECK(page.find("range: (0.0, 1.0]") != std::string::npos);
  CHECK(page.find("Γ") != std::string::npos);
  CHECK(run_command(host_binary() + " inspect broydn").output.find("did you mean 'broyden'") != std::string::npos);
}

TEST_CASE("run exits 0 on convergence, 1 on timeout, 2 on a bad config") {
  const std::string cfg = source_path("configs/linear_point_2dof.toml");
  const std::string out = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/cli-run";
  std::filesystem::remove_all(out);
  CHECK(run_command(host_binary() + " run " + cfg + " --quiet --out " + out).exit_code == 0);
  CHECK(
      run_command(host_binary() + " run " + cfg + " --quiet --set task.duration=0.5 --force --out " + out).exit_code ==
      1);
  CHECK(run_command(host_binary() + " run " + cfg + " --set estimator.gain=7 --force --out " + out).exit_code == 2);
  CHECK(run_command(host_binary() + " frobnicate").exit_code == 2);
}

TEST_CASE("validate: a misspelt key exits 2 with line, column and the right spelling") {
  std::string text = read_text(source_path("configs/linear_point_2dof.toml"));
  text.replace(text.find("damping  ="), 10, "dampnig  =");
  auto r = run_command(host_binary() + " validate " + write_temp("misspelt.toml", text));
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("misspelt.toml:") != std::string::npos);
  CHECK(r.output.find(":1: unknown key 'dampnig' in [controller] (robust_passivity); did you mean 'damping'?") !=
        std::string::npos);

  auto range = run_command(host_binary() + " validate " + source_path("configs/linear_point_2dof.toml") +
                           " --set estimator.gain=0");
  CHECK(range.exit_code == 2);
  CHECK(range.output.find("must be in (0.0, 1.0], got 0.0") != std::string::npos);
  CHECK(run_command(host_binary() + " validate " + source_path("configs/linear_point_2dof.toml")).exit_code == 0);
}

TEST_CASE("SIGINT and SIGTERM leave a complete log (batched writes flushed) and an 'interrupted' summary") {
  for (const int sig : {SIGINT, SIGTERM}) {
    CAPTURE(sig);
    const std::string out = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/cli-interrupted-" + std::to_string(sig);
    std::filesystem::remove_all(out);
    // A long run in wall-clock time, so it is surely still running when signalled.
    ChildProcess run = ChildProcess::spawn({host_binary(), "run", source_path("configs/linear_point_2dof.toml"),
                                            "--quiet", "--clock", "wall", "--set", "task.duration=60", "--out", out});
    // Signal once the run is under way (its log has rows), however loaded the machine is.
    for (int i = 0; i < 600; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      const std::string so_far = read_text(out + "/log.csv");
      if (std::count(so_far.begin(), so_far.end(), '\n') > 20) break;
    }
    run.signal(sig);
    CHECK(run.wait().describe() == "exit code 1");
    auto summary = nlohmann::json::parse(std::ifstream(out + "/summary.json"));
    CHECK(summary["stop_reason"] == "interrupted");
    CHECK(summary["converged"] == false);
    const std::string log = read_text(out + "/log.csv");
    REQUIRE(!log.empty());
    CHECK(log.back() == '\n');
    const long rows = std::count(log.begin(), log.end(), '\n') - 1;
    CHECK(rows == summary["cycles"].get<long>());
    CHECK(rows > 10);
  }
}

// Every message is one readable line that starts with
// "error:", and input that cannot be honoured is refused, not half-used.
TEST_CASE("command-line errors: one 'error:' line, exit 2 (CLI11, --seed -1, a newline in --set, --video x.txt)") {
  const std::string cfg = source_path("configs/linear_point_2dof.toml");
  const auto first_line = [](const std::string& s) { return s.substr(0, s.find('\n')); };
  for (const std::string& args : std::vector<std::string>{
           " run", " frobnicate", " run " + cfg + " --clock sundial", " conformance point --seed -1",
           " conformance point --seed 99999999999999999999999", " inspect"}) {
    CAPTURE(args);
    const auto r = run_command(host_binary() + args);
    CHECK(r.exit_code == 2);
    CHECK(first_line(r.output).rfind("error: ", 0) == 0);
  }
  CHECK(first_line(run_command(host_binary() + " conformance point --seed -1").output) ==
        "error: --seed: expected an integer from 0 to 18446744073709551615, got -1");

  // `--set 'task.seed=1\nfoo=2'` used to set the seed and drop foo unseen.
  const auto newline =
      run_command(host_binary() + " validate " + cfg + " --set \"$(printf 'task.seed=1\\nfoo=2')\"");  // sh, not bash
  CHECK(newline.exit_code == 2);
  CHECK(first_line(newline.output) ==
        "error: --set task.seed=1\\nfoo=2: an override is one line, KEY=VALUE: give each key its own --set");

  // A video name OpenCV cannot write: one line before the run, not a
  // many-line OpenCV assertion at the first frame and a run without video.
  const std::string out = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/cli-video";
  std::filesystem::remove_all(out);
  const auto video = run_command(host_binary() + " run " + cfg + " --quiet --out " + out + " --video " + out + ".txt");
  CHECK(video.exit_code == 2);
  // Located at the option, naming the [[observers]] table it stands for.
  CHECK(std::count(video.output.begin(), video.output.end(), '\n') == 1);
  CHECK(video.output.rfind("error: --video " + out + ".txt:", 0) == 0);
  CHECK(video.output.find("[observers[0]] (media.video) path: cannot write a video of that name (use a .avi or .mp4 "
                          "file name)\n") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(out + ".txt"));
  CHECK_FALSE(std::filesystem::exists(out + "/log.csv"));
}

// Config errors that used to have no line:col: a missing table, a value
// given under a deprecated name, a [safety] limit that turns itself off.
TEST_CASE("config errors carry file:line:col: a missing table, a deprecated name's value, an infinite limit") {
  const std::string text = read_text(source_path("configs/linear_point_2dof.toml"));
  std::string no_features = text;
  const auto at = no_features.find("[[features]]");
  no_features.replace(at, no_features.find("[estimator]") - at, "");
  const std::string missing = write_temp("missing-table.toml", no_features);
  auto r = run_command(host_binary() + " validate " + missing);
  CHECK(r.exit_code == 2);
  CHECK(r.output.rfind("error: " + missing + ":1:1: missing table [[features]]", 0) == 0);

  std::string alias = text;
  alias.replace(alias.find("initial_points"), 14, "points        ");  // the deprecated name
  alias.replace(alias.find("[[300.0, 200.0]]"), 16, "[0]");           // and a wrong type
  const std::string aliased = write_temp("alias.toml", alias);
  r = run_command(host_binary() + " validate " + aliased);
  CHECK(r.exit_code == 2);
  CAPTURE(r.output);
  CHECK(r.output.find("error: " + aliased + ":17:") != std::string::npos);

  r = run_command(host_binary() + " validate " + source_path("configs/linear_point_2dof.toml") +
                  " --set safety.max_velocity=inf");
  CHECK(r.exit_code == 2);
  CHECK(r.output.rfind("error: --set safety.max_velocity=inf:1:5: [safety] max_velocity: must be finite, got inf", 0) ==
        0);
  r = run_command(host_binary() + " validate " + source_path("configs/linear_point_2dof.toml") +
                  " --set 'safety.box_min=[1.0, 1.0]' --set 'safety.box_max=[2.0, 0.0]'");
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("box_min[1] = 1 is not below box_max[1] = 0: the box is empty") != std::string::npos);
}

// A signal in the first ~0.7 s (the host still loading ~260 libraries)
// used to kill it with no outputs. The handler is now main()'s
// first statement and the heavy OpenCV modules are not linked into the
// host; a signal from then on ends the run at its first cycle with the
// complete outputs of an interrupted run. Signalled the moment the
// handler is in place (no guessed delay), for SIGINT and SIGTERM.
TEST_CASE("a signal at the earliest moment the host can catch it still leaves complete outputs") {
  for (const int sig : {SIGINT, SIGTERM}) {
    CAPTURE(sig);
    const std::string out = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/cli-early-signal-" + std::to_string(sig);
    std::filesystem::remove_all(out);
    const auto t0 = std::chrono::steady_clock::now();
    ChildProcess run = ChildProcess::spawn({host_binary(), "run", source_path("configs/linear_point_2dof.toml"),
                                            "--quiet", "--clock", "wall", "--set", "task.duration=60", "--out", out});
    while (!catches_signal(run.pid(), SIGINT, host_binary())) {
      REQUIRE(!run.poll());  // still starting
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    MESSAGE("handler in place " << ms << " ms after fork and exec");
    run.signal(sig);
    CHECK(run.wait().describe() == "exit code 1");
    REQUIRE(std::filesystem::exists(out + "/summary.json"));
    auto summary = nlohmann::json::parse(std::ifstream(out + "/summary.json"));
    CHECK(summary["stop_reason"] == "interrupted");
    CHECK(std::filesystem::exists(out + "/config.toml"));
    const std::string log = read_text(out + "/log.csv");
    REQUIRE(!log.empty());
    CHECK(log.back() == '\n');
    CHECK(std::count(log.begin(), log.end(), '\n') - 1 == summary["cycles"].get<long>());
  }
}

TEST_CASE("probe prints the first measurement: dimensions, every tracked point, each block's η and target") {
  const std::string cfg = source_path("configs/sim_point_2dof.toml");
  const auto r = run_command(host_binary() + " probe " + cfg);
  INFO(r.output);
  CHECK(r.exit_code == 0);
  for (const char* text : {"m = 2 task coordinates, k = 5 tracked points", "features[0] (point): n = 1 points [2]",
                           "robots[0] (sim.arm): x[0..1] (2 DOF)",
                           "s (first frame, px):", "η (first frame):", "target [329.3, 212.1]", "x (robots) = ["})
    CHECK_MESSAGE(r.output.find(text) != std::string::npos, text);
  // --set reaches the pipeline; a misspelt key is the usual one-line error.
  const auto moved = run_command(host_binary() + " probe " + cfg + " --set 'features[0].points=[4]'");
  CHECK(moved.output.find("n = 1 points [4]") != std::string::npos);
  const auto typo = run_command(host_binary() + " probe " + cfg + " --set estimator.gian=0.1");
  CHECK(typo.exit_code == 2);
  CHECK(typo.output.find("did you mean 'gain'?") != std::string::npos);
}

TEST_CASE("probe of a task with more feature values than robot axes prints x with the robots' n coordinates") {
  // m = 12 Fourier values, n = 2 robot coordinates: x has 2 entries, not 12.
  const auto r = run_command(host_binary() + " probe " + source_path("configs/shape/contour_sponge_squeeze.toml"));
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK(r.output.find("m = 12 task coordinates, k = 32 tracked points") != std::string::npos);
  const auto at = r.output.find("x (robots) = [");
  REQUIRE(at != std::string::npos);
  const std::string x = r.output.substr(at, r.output.find(']', at) - at);
  CHECK(std::count(x.begin(), x.end(), ',') == 1);
}

TEST_CASE("find-target holds a velocity on the simulated object and prints x(0), x(T) and η(T)") {
  const std::string cfg = source_path("configs/sim_point_2dof.toml");
  const auto r = run_command(host_binary() + " find-target " + cfg + " '[0.01, 0.0]' 0.2");
  INFO(r.output);
  CHECK(r.exit_code == 0);
  for (const char* text : {"x(0) = [", "x(T) = [", "eta(T) = ["})
    CHECK_MESSAGE(r.output.find(text) != std::string::npos, text);
  CHECK(run_command(host_binary() + " find-target " + cfg + " '[0.01, 0.0]' -1").exit_code == 2);
}

TEST_CASE("find-target --out keeps the probe run, and refuses a directory that holds another output") {
  const std::string cfg = source_path("configs/sim_point_2dof.toml");
  const std::string out = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/cli-find-target-out";
  std::filesystem::remove_all(out);
  const auto r = run_command(host_binary() + " find-target " + cfg + " '[0.01, 0.0]' 0.2 --out " + out);
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK(r.output.find("eta(T) = [") != std::string::npos);
  CHECK(std::filesystem::exists(out + "/log.csv"));
  CHECK(read_text(out + "/summary.json").find("\"stop_reason\": \"timeout\"") != std::string::npos);
  // Again into the same directory: its summary would be read as the new probe's.
  const auto again = run_command(host_binary() + " find-target " + cfg + " '[0.01, 0.0]' 0.2 --out " + out);
  CHECK(again.exit_code == 2);
  CHECK(again.output.find("is not empty") != std::string::npos);
}
