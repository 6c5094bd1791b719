// `softservo find-target CONFIG V T [--set KEY=VALUE]...`: a physically
// reachable target η* for a simulated task. The object is deformed to a
// known configuration x* = x(0) + V·T by a fixed velocity V held for T
// seconds — broyden's initialisation phase with a constant v_slow that never
// hands over (neither by its flow criterion nor by its timeout), in a run
// that stops at T — and the features measured there
// (by the task's own camera, tracker and features) are printed: x(0), x(T)
// and η(T), to copy into the features' `target`. So CONFIG must use
// [estimator] plugin = "broyden"; its Â is not used (the condition guard is
// lifted for the probe run). The camera renders every cycle (fps 250, or
// $FPS: 1 / task.period for the paper's 4 ms) so the last frame shows the
// last pose. With several [[robots]], V has one entry per coordinate of x,
// the robots' axes in the order of their tables. `--out DIR` keeps the
// probe run there (a run's outputs: log.csv with the tracked points s(T), the
// outline a contour target was recorded from); without it the run goes to a
// temporary directory that is removed.
#include "cli/commands.hpp"
#include "util/messages.hpp"

#include <softservo/csv.hpp>
#include <softservo/error.hpp>
#include <softservo/process.hpp>

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>

namespace softservo::host {

namespace {

// The probe run: the task's own pipeline under the fixed command, into `out`.
ChildExit probe_run(const CommonOptions& common, const std::string& config, const std::string& v, double seconds,
                    const std::vector<std::string>& overrides, const std::string& out) {
  const char* fps = std::getenv("FPS");
  std::vector<std::string> argv{std::filesystem::read_symlink("/proc/self/exe").string()};
  for (const auto& dir : common.plugin_paths) argv.insert(argv.end(), {"--plugin-path", dir});
  const std::string t = fmt::format("{}", seconds);
  argv.insert(argv.end(), {"run", config, "--quiet", "--out", out});
  for (const std::string& set :
       {std::string("estimator.explore=\"slow_motion\""), std::string("estimator.explore_frequency=0"),
        "estimator.v_slow=" + v, std::string("estimator.small_error=1e-12"), "estimator.explore_timeout=" + t,
        // The phase also ends once the flow error has stayed below
        // small_error plus the measured noise's flow for explore_hold: with
        // a noisy tracker (a contour's jitter) that bound is not tiny, and
        // the probe handed over to the law part-way. A hold longer than
        // the run keeps the command fixed to the end.
        "estimator.explore_hold=" + fmt::format("{}", 2 * seconds + 1), "task.duration=" + t,
        std::string("safety.max_condition=1e300"), std::string("world.camera.fps=") + (fps && *fps ? fps : "250")})
    argv.insert(argv.end(), {"--set", set});
  for (const auto& set : overrides) argv.insert(argv.end(), {"--set", set});
  return run_process(argv, capture_both()).exit;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string listed(const std::vector<std::string>& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += fmt::format("{}{:.6g}", i ? ", " : "", std::stod(v[i]));
  return out + "]";
}

// x(0), x(T), η(T) from the probe run's log.
void print_result(const std::string& log) {
  csv::Reader in(log);
  if (!in.next()) throw Error(log + " is empty");
  std::map<std::string, std::size_t> col;
  const auto header = in.strings();
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  std::vector<std::string> first, last;
  while (in.next()) {
    if (!in.terminated()) break;  // a cut last line is not a measurement
    last = in.strings();
    if (first.empty()) first = last;
  }
  if (first.empty()) throw Error(log + " has no row");
  const auto pick = [&](const std::vector<std::string>& row, const char* prefix) {
    std::vector<std::string> out;
    for (int j = 0; col.count(prefix + std::to_string(j)); ++j) out.push_back(row[col[prefix + std::to_string(j)]]);
    return out;
  };
  std::cout << "x(0) = " << listed(pick(first, "x")) << "\n"
            << "x(T) = " << listed(pick(last, "x")) << "\n"
            << "eta(T) = " << listed(pick(last, "eta")) << "\n";
}

}  // namespace

int find_target_command(const CommonOptions& common, const std::string& config, const std::string& velocity,
                        double seconds, const std::vector<std::string>& overrides, const std::string& keep_dir) {
  std::string out = keep_dir;
  std::error_code ec;
  if (!keep_dir.empty() && std::filesystem::exists(keep_dir, ec) && !std::filesystem::is_empty(keep_dir, ec)) {
    // Its summary.json would be read as this probe's: never mix two runs.
    print_error(keep_dir + " is not empty: find-target --out needs a new or empty directory");
    return kExitUsage;
  }
  if (out.empty()) {
    out = (std::filesystem::temp_directory_path() / "softservo-find-target-XXXXXX").string();
    if (!::mkdtemp(out.data())) {
      print_error("cannot make a directory for the probe run in " + out);
      return kExitUsage;
    }
  }
  const auto cleanup = [&] {
    if (!keep_dir.empty()) return;  // asked for: the probe run stays
    std::error_code ec;
    std::filesystem::remove_all(out, ec);
  };
  try {
    const ChildExit run = probe_run(common, config, velocity, seconds, overrides, out);
    const std::string summary = read_text(out + "/summary.json");
    if (!std::regex_search(summary, std::regex("\"stop_reason\": *\"timeout\""))) {
      print_error("the probe run did not run to its end (" + run.describe() + "):\n" + summary);
      cleanup();
      return kExitNotConverged;
    }
    print_result(out + "/log.csv");
  } catch (const std::exception& e) {
    print_error(e.what());
    cleanup();
    return kExitUsage;
  }
  cleanup();
  return kExitOk;
}

}  // namespace softservo::host
