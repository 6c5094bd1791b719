// `softservo sweep STUDY.toml --out DIR`: a robustness study, on one machine
// or as one shard of a cluster job array (docs/studies.md). The merge of
// shards is cli/sweep_merge_command.cpp.
#include "cli/commands.hpp"
#include "cli/stop_signals.hpp"
#include "softservo/error.hpp"
#include "sweep/case_plan.hpp"
#include "sweep/study_info.hpp"
#include "sweep/study_report.hpp"
#include "sweep/study_runner.hpp"
#include "util/checked_file.hpp"
#include "util/messages.hpp"
#include "util/output_dir.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include <unistd.h>

namespace softservo::host {

namespace {

namespace fs = std::filesystem;

// The most cases a sweep runs at once: more would only thrash the machine.
constexpr int kMaxJobs = 4096;

// A count written as plain decimal digits: no sign, space, hex or suffix
// ("0x10", " 1", "+1", "" are refused, not read as something else).
bool parse_count(const std::string& s, int max, int& value) {
  if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos) return false;
  value = std::stoi(s);
  return value >= 1 && value <= max;
}

// "I/N" with 1 <= I <= N, both plain decimal.
bool parse_shard(const std::string& s, int& shard, int& shards) {
  const auto slash = s.find('/');
  return slash != std::string::npos && parse_count(s.substr(0, slash), 1 << 30, shard) &&
         parse_count(s.substr(slash + 1), 1 << 30, shards) && shard <= shards;
}

// --shard and --jobs, strictly; 0 when both are good, else the exit code.
int parse_sweep_numbers(const SweepCommandOptions& opt, int& shard, int& shards, int& jobs) {
  shard = shards = 1;
  if (opt.shard && !parse_shard(*opt.shard, shard, shards)) {
    print_error("--shard '" + *opt.shard + "': expected I/N with 1 <= I <= N, e.g. --shard 2/8");
    return kExitUsage;
  }
  jobs = opt.default_jobs;
  if (opt.jobs && !parse_count(*opt.jobs, kMaxJobs, jobs)) {
    print_error(fmt::format("--jobs '{}': expected a whole number from 1 to {}, e.g. --jobs 4", *opt.jobs, kMaxJobs));
    return kExitUsage;
  }
  return 0;
}

// An earlier sweep of the same study in `dir` is resumed: its finished
// cases are reused by their config hash (docs/studies.md). An earlier
// study of another file is refused unless --force, which, like --force on
// the same study, removes the earlier study's own files and starts afresh.
void prepare_study_dir(const std::string& dir, const Study& study, bool force) {
  if (force) return prepare_output_dir(dir, study_layout(), true);
  std::optional<StudyInfo> info;
  try {
    info = read_study_info(dir);
  } catch (const std::exception& e) {
    throw Error(std::string(e.what()) + "; --force replaces the study in " + dir + ", or choose another directory");
  }
  if (!info) return;  // new, or a sweep killed before it wrote study.json: its cases resume by hash
  std::error_code ec1, ec2;
  if (!info->study.empty() && fs::weakly_canonical(info->study, ec1) == fs::weakly_canonical(study.path, ec2)) return;
  throw Error(dir + " holds an earlier study" + (info->study.empty() ? "" : " of " + info->study) +
              " (study.json); --force replaces it, or choose another directory");
}

// Runs the planned cases and writes the study's outputs. study.json comes
// first, so that a sweep stopped by anything (a full disk included) is
// known as this study's and resumes when run again.
int run_planned(const Study& study, const StudyPlan& plan, const SweepCommandOptions& opt, int shard, int shards,
                int jobs) {
  std::error_code ec;
  fs::create_directories(opt.out_dir, ec);
  if (ec) throw OutputError("cannot write " + opt.out_dir + ": " + ec.message());
  write_study_info(opt.out_dir, {study.name, study.path, shard, shards, static_cast<long long>(study.cases.size()),
                                 static_cast<long long>(plan.cases.size())});
  SweepOptions so;
  so.out_dir = opt.out_dir;
  so.jobs = jobs;
  so.progress = ::isatty(2) == 1;
  so.interrupt = &stop_signal_received();
  SweepTally tally;
  const ResultsTable table = run_study(study, plan, so, tally);
  write_results_csv(table, opt.out_dir + "/results.csv");
  if (tally.interrupted) {
    print_error(
        fmt::format("interrupted: {} of {} cases recorded in {}/results.csv; run the same command again to finish",
                    table.rows.size(), tally.cases, opt.out_dir));
    return kExitNotConverged;
  }
  const std::string summary = write_study_report(table, study.name, opt.out_dir);
  if (tally.unwritten > 0) {
    print_error(fmt::format(
        "{} ({} of {} cases could not write their outputs; make room and run the same command again to run them)",
        tally.first_unwritten, tally.unwritten, tally.cases));
    return kExitNotConverged;
  }
  std::cout << fmt::format(
      "sweep {}: {} cases ({} run, {} already done), {} converged, {} did not, {} failed; "
      "oracle twins: {} ({} run)\n",
      study.name, tally.cases, tally.ran, tally.skipped, tally.converged, tally.cases - tally.converged - tally.failed,
      tally.failed, tally.twins, tally.twins_ran);
  std::cout << "outputs: " << opt.out_dir << "/results.csv, " << summary << "\n";
  return kExitOk;
}

}  // namespace

int sweep_command(const CommonOptions& common, const SweepCommandOptions& opt) {
  int shard = 1, shards = 1, jobs = 1;
  if (const int bad = parse_sweep_numbers(opt, shard, shards, jobs)) return bad;
  install_stop_signal_handlers();  // main() did already; a case interrupted stops the sweep
  Study study;
  StudyPlan plan;
  try {
    study = load_study(opt.study);
    const std::string exe = fs::read_symlink("/proc/self/exe").string();
    plan = plan_study(study, common, exe, opt.out_dir, shard, shards);
    if (!opt.dry_run) prepare_study_dir(opt.out_dir, study, opt.force);  // before a line of output
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitUsage;
  }
  std::cout << fmt::format(
      "sweep {}: {} cases{}, {} oracle twin run(s); every case checked\n", study.name, plan.cases.size(),
      shards > 1 ? fmt::format(" (shard {}/{} of {})", shard, shards, study.cases.size()) : "", plan.twins.size());
  if (opt.dry_run) {
    for (const auto& c : plan.cases) std::cout << c.run.id << ": " << c.run.command() << "\n";
    return kExitOk;
  }
  try {
    return run_planned(study, plan, opt, shard, shards, jobs);
  } catch (const OutputError& e) {
    // What finished is recorded case by case: the same command resumes it.
    print_error(std::string(e.what()) +
                " (the cases finished so far are kept: make room and run the same command again to resume)");
    return kExitNotConverged;
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitUsage;
  }
}

}  // namespace softservo::host
