// The command line as a user meets it: exit codes and messages.
#include "test_support.hpp"

#include <doctest/doctest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

using softservo::testing::host_binary;
using softservo::testing::run_command;
using softservo::testing::source_path;

namespace {
std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/" + name;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path) << text;
  return path;
}
std::string read_file(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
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
  CHECK(run_command(host_binary() + " run " + cfg + " --quiet --out " + out).exit_code == 0);
  CHECK(run_command(host_binary() + " run " + cfg + " --quiet --set task.duration=0.5 --out " + out).exit_code == 1);
  CHECK(run_command(host_binary() + " run " + cfg + " --set estimator.gain=7 --out " + out).exit_code == 2);
  CHECK(run_command(host_binary() + " frobnicate").exit_code == 2);
}

TEST_CASE("validate: a misspelt key exits 2 with line, column and the right spelling") {
  std::string text = read_file(source_path("configs/linear_point_2dof.toml"));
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
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      // A long run in wall-clock time, so it is surely still running when signalled.
      execl(host_binary().c_str(), "softservo", "run", source_path("configs/linear_point_2dof.toml").c_str(), "--quiet",
            "--clock", "wall", "--set", "task.duration=60", "--out", out.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    // Signal once the run is under way (its log has rows), however loaded the machine is.
    for (int i = 0; i < 600; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      const std::string so_far = read_file(out + "/log.csv");
      if (std::count(so_far.begin(), so_far.end(), '\n') > 20) break;
    }
    kill(pid, sig);
    int status = 0;
    waitpid(pid, &status, 0);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 1);
    auto summary = nlohmann::json::parse(std::ifstream(out + "/summary.json"));
    CHECK(summary["stop_reason"] == "interrupted");
    CHECK(summary["converged"] == false);
    const std::string log = read_file(out + "/log.csv");
    REQUIRE(!log.empty());
    CHECK(log.back() == '\n');
    const long rows = std::count(log.begin(), log.end(), '\n') - 1;
    CHECK(rows == summary["cycles"].get<long>());
    CHECK(rows > 10);
  }
}
