// `softservo sweep` as a user runs it: child processes, failures, resume,
// shards and merge, figures, and a bad study refused before anything runs.
#include "sweep/results_table.hpp"
#include "sweep_support.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

using namespace softservo::host;
using softservo::testing::run_command;
using sweeptest::host;
using sweeptest::linear_pipeline;
using sweeptest::read_text;
using sweeptest::work_dir;
using sweeptest::write_study;

namespace fs = std::filesystem;

namespace {

// 5 rolls × 5 gains × 2 seeds = 50 cases of the linear task.
std::string fifty_case_study() {
  return R"([study]
name = "linear-50"
timeout_s = 300
seeds = [1, 2]

[[groups]]
name = "lin"
pipeline = ")" +
         linear_pipeline() + R"("
set = { "task.duration" = 20.0 }
[groups.axes]
"tracker.roll_deg" = [0.0, 10.0, 20.0, 30.0, 45.0]
"estimator.gain" = [0.005, 0.01, 0.02, 0.05, 0.1]
)";
}

std::string sweep(const std::string& study, const std::string& out, const std::string& extra = "") {
  return host() + " sweep " + study + " --out " + out + " " + extra;
}

// The rows as text without what legitimately differs between two runs of
// one case: the process's wall time and the command's --out directory.
std::map<int, std::string> comparable_rows(const std::string& csv) {
  std::map<int, std::string> out;
  for (const auto& r : read_results_csv(csv).rows) {
    std::string s = r.id + "|" + r.group + "|" + r.seed + "|";
    for (const auto& v : r.values) s += v + "|";
    s += (r.converged ? "1|" : "0|") + r.stop_reason + "|" + std::to_string(r.converge_time_s.value_or(-1)) + "|" +
         std::to_string(r.final_error_norm.value_or(-1)) + "|" + std::to_string(r.init_time_s.value_or(-1)) + "|" +
         r.failure;
    out[r.index] = s;
  }
  return out;
}

}  // namespace

TEST_CASE(
    "a 50-case study with --jobs 2: results.csv, summary.md, figures; a re-run does no work; shards merge "
    "to the same rows") {
  const std::string study = write_study("fifty", fifty_case_study());
  const std::string out = work_dir("fifty") + "/all";
  fs::remove_all(out);
  auto r = run_command(sweep(study, out, "--jobs 2"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(r.output.find("sweep linear-50: 50 cases (50 run, 0 already done)") != std::string::npos);

  const ResultsTable t = read_results_csv(out + "/results.csv");
  REQUIRE(t.rows.size() == 50);
  CHECK(t.keys == std::vector<std::string>{"tracker.roll_deg", "estimator.gain"});
  int converged = 0;
  for (const auto& row : t.rows) {
    CHECK(row.failure.empty());
    CHECK(row.wall_time_s.value_or(0) > 0);
    converged += row.converged;
    if (row.converged) {
      CHECK(row.stop_reason == "converged");
      CHECK(row.converge_time_s.value_or(-1) > 0);
      CHECK(row.converge_time_s.value_or(99) <= 20.0);
      CHECK(row.final_error_norm.value_or(99) < 1.5);
    }
    CHECK(fs::exists(out + "/cases/" + row.id + "/summary.json"));
    CHECK(fs::exists(out + "/cases/" + row.id + "/case.json"));
  }
  // The linear task converges for every roll up to 45° and gain here (Broyden learns the roll).
  CHECK(converged == 50);
  // The same case run by hand gives the same converge time: the sweep runs what it says.
  {
    const auto& row = t.rows[17];
    const std::string again = work_dir("fifty") + "/by-hand";
    const std::string cmd = row.command.substr(0, row.command.find(" --out ")) + " --out " + again;
    CHECK(run_command(cmd).exit_code == 0);
    const auto j = nlohmann::json::parse(read_text(again + "/summary.json"));
    CHECK(j["converge_time_s"].get<double>() == *row.converge_time_s);
    CHECK(j["final_error_norm"].get<double>() == *row.final_error_norm);
  }
  const std::string summary = read_text(out + "/summary.md");
  CHECK(summary.find("50 cases: 50 converged (100%)") != std::string::npos);
  CHECK(summary.find("## `tracker.roll_deg`") != std::string::npos);
  CHECK(summary.find("| `45.0` | lin | 10 | 10 | 100% |") != std::string::npos);
  for (const char* png : {"axis_tracker.roll_deg.png", "axis_estimator.gain.png"}) {
    CHECK_MESSAGE(fs::file_size(out + "/" + png) > 5000, png);
    CHECK(summary.find(std::string("](") + png + ")") != std::string::npos);
  }

  // A re-run does no work.
  const auto first_rows = comparable_rows(out + "/results.csv");
  {
    const auto before = fs::last_write_time(out + "/cases/" + t.rows[0].id + "/log.csv");
    auto again = run_command(sweep(study, out, "--jobs 2"));
    INFO(again.output);
    CHECK(again.exit_code == 0);
    CHECK(again.output.find("50 cases (0 run, 50 already done)") != std::string::npos);
    CHECK(fs::last_write_time(out + "/cases/" + t.rows[0].id + "/log.csv") == before);
    CHECK(comparable_rows(out + "/results.csv") == first_rows);
    // A case whose recorded config hash is not its pipeline's any more runs again, alone.
    const std::string record = out + "/cases/" + t.rows[3].id + "/case.json";
    std::string j = read_text(record);
    j.replace(j.find("\"config_hash\": \"") + 16, 4, "zzzz");
    std::ofstream(record) << j;
    auto third = run_command(sweep(study, out, "--jobs 2"));
    CHECK(third.output.find("50 cases (1 run, 49 already done)") != std::string::npos);
  }
}

TEST_CASE("shards 1/3, 2/3, 3/3 merged give the rows of the unsharded study") {
  const std::string study = write_study("shards", R"([study]
timeout_s = 300
seeds = [1, 2]
[[groups]]
name = "lin"
pipeline = ")" + linear_pipeline() + R"("
axes = { "tracker.roll_deg" = [0.0, 20.0, 45.0], "estimator.gain" = [0.01, 0.1] }
[[groups]]
name = "fixed"
pipeline = ")" + linear_pipeline() + R"("
seeds = [1]
[[groups.cases]]
estimator = { plugin = "fixed", matrix = [[2.0, 0.3], [-0.4, 1.5]] }
)");
  const std::string out = work_dir("shards") + "/all";
  fs::remove_all(out);
  auto whole = run_command(sweep(study, out, "--jobs 2"));
  INFO(whole.output);
  REQUIRE(whole.exit_code == 0);
  REQUIRE(read_results_csv(out + "/results.csv").rows.size() == 13);
  {
    std::string dirs;
    int total = 0;
    for (int i = 1; i <= 3; ++i) {
      const std::string d = work_dir("shards") + "/shard-" + std::to_string(i);
      fs::remove_all(d);
      auto s = run_command(sweep(study, d, "--jobs 2 --shard " + std::to_string(i) + "/3"));
      INFO(s.output);
      REQUIRE(s.exit_code == 0);
      total += static_cast<int>(read_results_csv(d + "/results.csv").rows.size());
      dirs += " " + d;
    }
    CHECK(total == 13);
    const std::string merged = work_dir("shards") + "/merged";
    fs::remove_all(merged);
    auto m = run_command(host() + " sweep merge" + dirs + " --out " + merged);
    INFO(m.output);
    REQUIRE(m.exit_code == 0);
    CHECK(comparable_rows(merged + "/results.csv") == comparable_rows(out + "/results.csv"));
    CHECK(fs::exists(merged + "/axis_estimator.png"));
    // A missing shard is said, not hidden.
    auto partial =
        run_command(host() + " sweep merge " + work_dir("shards") + "/shard-1 --force --out " + merged + "-1");
    CHECK(partial.output.find("warning: 1 of 3 shards merged") != std::string::npos);
  }
}

TEST_CASE(
    "a case killed mid-run, one that aborts and one that hangs are recorded as failures; the study "
    "completes") {
  const std::string robot = R"("robots[0]" = { plugin = "test.dying", dof = 2, die_at = 0.4, how = )";
  // The hang has its own group for its short timeout (a normal case has the study's).
  const std::string study = write_study("dying", R"([study]
timeout_s = 300

[[groups]]
name = "lin"
pipeline = ")" + linear_pipeline() + R"("
[[groups.cases]]
"tracker.roll_deg" = 0.0
[[groups.cases]]
)" + robot + R"("kill" }
[[groups.cases]]
)" + robot + R"("abort" }
[[groups.cases]]
"tracker.roll_deg" = 30.0

[[groups]]
name = "hang"
timeout_s = 20
pipeline = ")" + linear_pipeline() + R"("
[[groups.cases]]
)" + robot + R"("hang" }
)");
  const std::string out = work_dir("dying") + "/out";
  fs::remove_all(out);
  auto r = run_command(sweep(study, out, "--jobs 2 --plugin-path " SOFTSERVO_TEST_PLUGIN_DIR));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const ResultsTable t = read_results_csv(out + "/results.csv");
  REQUIRE(t.rows.size() == 5);
  CHECK(t.rows[0].converged);
  CHECK(t.rows[3].converged);
  CHECK(t.rows[1].failure == "killed by signal 9 (SIGKILL)");
  CHECK(t.rows[2].failure == "killed by signal 6 (SIGABRT)");
  CHECK(t.rows[4].failure == "timed out after 20 s");
  for (int i : {1, 2, 4}) {
    CHECK_FALSE(t.rows[i].converged);
    CHECK(t.rows[i].stop_reason == "failed");
  }
  // They died mid-run, after the outputs were opened: the log has its header.
  // Its rows may be gone: a SIGKILL loses up to one batch of log.csv (256
  // rows, docs/realtime-and-safety.md), and the robot died at 0.4 s = 100 cycles.
  for (int i : {1, 2}) CHECK(read_text(out + "/cases/" + t.rows[i].id + "/log.csv").rfind("t,phase,", 0) == 0);
  // The hang was ended at its timeout, not left behind: SIGTERM, then SIGKILL.
  CHECK(*t.rows[4].wall_time_s >= 20.0);
  CHECK(*t.rows[4].wall_time_s < 60.0);
  const std::string summary = read_text(out + "/summary.md");
  CHECK(summary.find("3 failed") != std::string::npos);
  CHECK(summary.find("killed by signal 9 (SIGKILL). Reproduce with") != std::string::npos);
  CHECK(summary.find(t.rows[1].command) != std::string::npos);
  // The reproducing command does reproduce: the run is killed again.
  auto again = run_command(t.rows[1].command);
  CHECK(again.exit_code == 128 + 9);  // the shell run_command runs reports SIGKILL as 128 + 9
  // A failed case is run again by the next sweep (it may have been the machine's fault).
  auto rerun = run_command(sweep(study, out, "--jobs 2 --plugin-path " SOFTSERVO_TEST_PLUGIN_DIR));
  CHECK(rerun.output.find("5 cases (3 run, 2 already done)") != std::string::npos);
}

TEST_CASE("an oracle twin gives the time ratio; cases that differ only in what it replaces share one twin") {
  const std::string study = write_study("oracle", R"([[groups]]
name = "lin"
pipeline = ")" + linear_pipeline() + R"("
oracle = { estimator = { plugin = "fixed", matrix = [[2.0, 0.3], [-0.4, 1.5]] } }
axes = { "estimator.gain" = [0.01, 0.1] }
)");
  const std::string out = work_dir("oracle") + "/out";
  fs::remove_all(out);
  auto r = run_command(sweep(study, out, "--jobs 2"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(r.output.find("oracle twins: 1 (1 run)") != std::string::npos);
  const ResultsTable t = read_results_csv(out + "/results.csv");
  REQUIRE(t.rows.size() == 2);
  for (const auto& row : t.rows) {
    REQUIRE(row.converged);
    REQUIRE(row.oracle_converge_time_s);
    REQUIRE(row.time_ratio);
    CHECK(*row.time_ratio == doctest::Approx(*row.converge_time_s / *row.oracle_converge_time_s));
  }
  CHECK(*t.rows[0].oracle_converge_time_s == *t.rows[1].oracle_converge_time_s);
}

TEST_CASE("an invalid study exits 2 with file:line:col before any case runs") {
  const std::string out = work_dir("invalid") + "/out";
  auto refused = [&](const std::string& name, const std::string& text, const std::string& expected) {
    fs::remove_all(out);
    const std::string study = write_study(name, text);
    auto r = run_command(sweep(study, out));
    INFO(r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.rfind("error: " + study + ":", 0) == 0);  // the first line, at the study file
    CHECK(r.output.find(expected) != std::string::npos);
    CHECK_FALSE(fs::exists(out + "/cases"));
  };
  const std::string head = "[[groups]]\nname = \"lin\"\npipeline = \"" + linear_pipeline() + "\"\n";
  // The last value of an axis is out of the estimator's range: refused at that value, before the 3 good ones run.
  refused("bad-value", head + "[groups.axes]\n\"estimator.gain\" = [0.01, 0.02, 0.05, 7.0]\n", ":5:39: case lin-");
  refused("bad-value", head + "[groups.axes]\n\"estimator.gain\" = [0.01, 0.02, 0.05, 7.0]\n",
          "must be in (0.0, 1.0], got 7.0");
  refused("bad-key", head + "[[groups.cases]]\n\"estimator.gian\" = 0.1\n", ":5:20: case lin-");
  refused("bad-key", head + "[[groups.cases]]\n\"estimator.gian\" = 0.1\n", "did you mean 'gain'?");
  refused("bad-plugin", head + "[[groups.cases]]\n\"estimator.plugin\" = \"broydn\"\n", ":5:22: case lin-");
  refused("bad-study-key", "[study]\nseed = [1]\n" + head,
          ":2:1: unknown key 'seed' in [study]; did you mean 'seeds'?");
  auto shard = run_command(sweep(write_study("shard", head), out, "--shard 4/3"));
  CHECK(shard.exit_code == 2);
  CHECK(shard.output.find("error: --shard '4/3': expected I/N") != std::string::npos);
}

// The same study into its DIR resumes; another study
// there is refused unless --force, which starts afresh without a stale case.
TEST_CASE("an output directory of another study is refused unless --force; the same study resumes") {
  const std::string head = "[[groups]]\nname = \"lin\"\npipeline = \"" + linear_pipeline() + "\"\n";
  const std::string first = write_study("dir-first", head + "[groups.axes]\n\"estimator.gain\" = [0.01, 0.02]\n");
  const std::string second = write_study("dir-second", head + "[groups.axes]\n\"estimator.gain\" = [0.05]\n");
  const std::string out = work_dir("dir-owner") + "/out";
  fs::remove_all(out);
  REQUIRE(run_command(sweep(first, out, "--jobs 2")).exit_code == 0);
  const auto resumed = run_command(sweep(first, out, "--jobs 2"));
  CHECK(resumed.exit_code == 0);
  CHECK(resumed.output.find("2 cases (0 run, 2 already done)") != std::string::npos);
  const auto refused = run_command(sweep(second, out));
  CHECK(refused.exit_code == 2);
  CHECK(refused.output.rfind("error: " + out + " holds an earlier study of " + first +
                                 " (study.json); --force replaces it, or choose another directory",
                             0) == 0);
  const auto forced = run_command(sweep(second, out, "--force"));
  INFO(forced.output);
  CHECK(forced.exit_code == 0);
  CHECK(read_results_csv(out + "/results.csv").rows.size() == 1);
  int case_dirs = 0;
  for (const auto& e : fs::directory_iterator(out + "/cases")) case_dirs += e.is_directory() ? 1 : 0;
  CHECK(case_dirs == 1);  // the first study's two cases are gone
}
