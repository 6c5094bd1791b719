// The subcommands of `softservo` (docs/architecture.md §5). Each returns the process
// exit code: 0 success (run: converged), 1 ran but did not converge or
// stopped on a fault, 2 bad usage / bad config / plugin load failure.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace softservo::host {

constexpr int kExitOk = 0;
constexpr int kExitNotConverged = 1;
constexpr int kExitUsage = 2;
// conformance: no check of a component's kind ran (every one skipped).
constexpr int kExitUntested = 3;

struct CommonOptions {
  std::vector<std::string> plugin_paths;  // --plugin-path
};

struct RunCommandOptions {
  std::string config;
  std::vector<std::string> overrides;  // --set KEY=VALUE
  std::string out_dir;
  std::string clock = "virtual";
  std::string video;
  std::string record;
  bool display = false;
  bool pick = false;  // click the tracker's initial points on the first frame
  bool snapshot = false;
  bool quiet = false;
  bool force = false;  // replace an earlier run in --out (and an earlier recording in --record)
};

int run_command(const CommonOptions& common, const RunCommandOptions& opt);

struct SweepCommandOptions {
  std::string study;    // the study file (TOML)
  std::string out_dir;  // DIR: results.csv, summary.md, figures, cases/<id>/
  // As typed, parsed strictly by the command (none: not given).
  std::optional<std::string> jobs;   // cases run at once, 1 to 4096
  std::optional<std::string> shard;  // "I/N": run every N-th case from the I-th; none: all
  int default_jobs = 1;              // without --jobs: the number of cores
  bool dry_run = false;              // check every case and list the commands, run nothing
  bool force = false;                // replace an earlier study in --out instead of resuming it or refusing
};
// Exit 0 when every case of the study (shard) has a result, crashed or not;
// 1 when interrupted or when an output could not be written (the study then
// resumes when run again); 2 on a bad study file, bad --jobs or --shard, or
// a case that fails its check.
int sweep_command(const CommonOptions& common, const SweepCommandOptions& opt);
// Joins the results.csv of shards into out_dir (results, summary, figures).
// Exit 0; 1 when a shard is missing or incomplete (merged and said) or an
// output could not be written; 2 on an input that is not a shard of the
// study or an --out that is, holds or lies inside an input.
int sweep_merge_command(const std::vector<std::string>& dirs, const std::string& out_dir, bool force);
int validate_command(const CommonOptions& common, const std::string& config, const std::vector<std::string>& overrides);
// --json: the descriptions as JSON (softservo::to_json), the data the Python package returns.
int plugins_command(const CommonOptions& common, bool json = false);
int inspect_command(const CommonOptions& common, const std::string& name, bool json = false);
// The first measurement of a pipeline — dimensions, the tracked points s,
// each block's η beside its target — with nothing commanded (probe_command.cpp).
int probe_command(const CommonOptions& common, const std::string& config, const std::vector<std::string>& overrides);
// A reachable target: the simulated object deformed by a fixed velocity v
// held for T s, then x and η printed there (find_target_command.cpp). With
// `keep_dir` the probe run's outputs are kept there (its log.csv holds the
// tracked points s(T): a contour target's outline, for figures).
int find_target_command(const CommonOptions& common, const std::string& config, const std::string& velocity,
                        double seconds, const std::vector<std::string>& overrides, const std::string& keep_dir = "");
struct ConformanceCommandOptions {
  std::string target;                  // library file or component name
  std::uint64_t seed = 1;              // --seed
  std::vector<std::string> overrides;  // --set KEY=VALUE: check with these parameter values
  int points = 0;                      // --points N: features only at n = N
  bool list = false;                   // --list: print the checks and what each proves
  // --known-failure COMPONENT:CHECK: a failure the author knows of and
  // tracks; printed as KNOWN with its measurement, not counted as failed.
  std::vector<std::string> known_failures;
  // --peer "CMD ...": the robot drivers' peer (a fake robot, a bridge),
  // started for each robot check.
  std::string peer;
  // --untested-ok COMPONENT: an UNTESTED verdict expected for it (a sim
  // component made only with a [world]): shown, not counted.
  std::vector<std::string> untested_ok;
};
// Exit 1 on any failed check, 3 when nothing failed but a component went
// untested (conformance_command.cpp).
int conformance_command(const CommonOptions& common, const ConformanceCommandOptions& opt);
// Writes a ready-to-build plugin skeleton of `kind` into `dir` (new_plugin_command.cpp).
int new_plugin_command(const std::string& kind, const std::string& name, const std::string& dir);
int report_command(const std::vector<std::string>& runs, const std::string& out, bool force);
// The offline identification of an [estimator] that implements
// softservo::Identifiable: its testing deformations through the loop, then
// its fit, written to out_file (identify_command.cpp). Exit 2 when the
// estimator offers no identification, 1 when the motion stopped early.
int identify_command(const CommonOptions& common, const std::string& config, const std::vector<std::string>& overrides,
                     const std::string& out_file);

}  // namespace softservo::host
