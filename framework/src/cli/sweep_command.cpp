// `softservo sweep STUDY.toml --out DIR` and `softservo sweep merge DIR...
// --out DIR`: robustness studies, on one machine or as shards of a cluster
// job array (docs/studies.md).
#include "cli/commands.hpp"
#include "cli/stop_signals.hpp"
#include "softservo/error.hpp"
#include "sweep/case_plan.hpp"
#include "sweep/study_report.hpp"
#include "sweep/study_runner.hpp"
#include "util/messages.hpp"
#include "util/output_dir.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>

#include <unistd.h>

namespace softservo::host {

namespace {

namespace fs = std::filesystem;

// "I/N" with 1 <= I <= N.
bool parse_shard(const std::string& s, int& shard, int& shards) {
  if (s.empty()) return shard = shards = 1, true;
  const auto slash = s.find('/');
  if (slash == std::string::npos) return false;
  try {
    std::size_t a = 0, b = 0;
    shard = std::stoi(s.substr(0, slash), &a);
    shards = std::stoi(s.substr(slash + 1), &b);
    if (a != slash || b != s.size() - slash - 1) return false;
  } catch (const std::exception&) {
    return false;
  }
  return shards >= 1 && shard >= 1 && shard <= shards;
}

// Which study and shard a directory holds, for merge's checks.
void write_study_info(const std::string& dir, const Study& study, int shard, int shards, int cases) {
  nlohmann::json j{{"name", study.name},
                   {"study", study.path},
                   {"shard", shard},
                   {"shards", shards},
                   {"cases_in_study", study.cases.size()},
                   {"cases_in_shard", cases}};
  std::ofstream(dir + "/study.json") << j.dump(2) << "\n";
}

// An earlier sweep of the same study in `dir` is resumed: its finished
// cases are reused by their config hash (docs/studies.md). An earlier
// study of another file is refused unless --force, which, like --force on
// the same study, removes the earlier study's own files and starts afresh.
void prepare_study_dir(const std::string& dir, const Study& study, bool force) {
  if (force) return prepare_output_dir(dir, study_layout(), true);
  std::ifstream info(dir + "/study.json");
  if (!info) return;  // new, or a sweep killed before it wrote study.json: its cases resume by hash
  const auto j = nlohmann::json::parse(info, nullptr, false);
  const std::string earlier = j.is_discarded() ? std::string() : j.value("study", "");
  std::error_code ec1, ec2;
  if (!earlier.empty() && fs::weakly_canonical(earlier, ec1) == fs::weakly_canonical(study.path, ec2)) return;
  throw Error(dir + " holds an earlier study" + (earlier.empty() ? "" : " of " + earlier) +
              " (study.json); --force replaces it, or choose another directory");
}

}  // namespace

int sweep_command(const CommonOptions& common, const SweepCommandOptions& opt) {
  int shard = 1, shards = 1;
  if (!parse_shard(opt.shard, shard, shards)) {
    print_error("--shard " + opt.shard + ": expected I/N with 1 <= I <= N, e.g. --shard 2/8");
    return kExitUsage;
  }
  if (opt.jobs < 1) {
    print_error("--jobs " + std::to_string(opt.jobs) + ": at least 1");
    return kExitUsage;
  }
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
    SweepOptions so;
    so.out_dir = opt.out_dir;
    so.jobs = opt.jobs;
    so.progress = ::isatty(2) == 1;
    so.interrupt = &stop_signal_received();
    SweepTally tally;
    const ResultsTable table = run_study(study, plan, so, tally);
    write_results_csv(table, opt.out_dir + "/results.csv");
    write_study_info(opt.out_dir, study, shard, shards, tally.cases);
    if (tally.interrupted) {
      print_error(
          fmt::format("interrupted: {} of {} cases recorded in {}/results.csv; run the same command again to "
                      "finish",
                      table.rows.size(), tally.cases, opt.out_dir));
      return kExitNotConverged;
    }
    const std::string summary = write_study_report(table, study.name, opt.out_dir);
    std::cout << fmt::format(
        "sweep {}: {} cases ({} run, {} already done), {} converged, {} did not, {} failed; "
        "oracle twins: {} ({} run)\n",
        study.name, tally.cases, tally.ran, tally.skipped, tally.converged,
        tally.cases - tally.converged - tally.failed, tally.failed, tally.twins, tally.twins_ran);
    std::cout << "outputs: " << opt.out_dir << "/results.csv, " << summary << "\n";
    return kExitOk;
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitUsage;
  }
}

int sweep_merge_command(const std::vector<std::string>& dirs, const std::string& out_dir, bool force) {
  try {
    ResultsTable merged;
    std::map<int, std::string> id_of, from;
    std::string name;
    std::set<int> shards_seen;
    int shards = 0;
    for (std::size_t d = 0; d < dirs.size(); ++d) {
      const std::string path = dirs[d] + "/results.csv";
      ResultsTable t = read_results_csv(path);
      if (d == 0)
        merged.keys = t.keys;
      else if (t.keys != merged.keys)
        throw Error(path + " varies other keys than " + dirs[0] + "/results.csv: not shards of one study");
      if (std::ifstream info(dirs[d] + "/study.json"); info) {
        const auto j = nlohmann::json::parse(info, nullptr, false);
        if (!j.is_discarded()) {
          const std::string n = j.value("name", "");
          if (!name.empty() && n != name)
            throw Error(dirs[d] + " holds study '" + n + "', " + dirs[0] + " study '" + name + "'");
          name = n;
          shards_seen.insert(j.value("shard", 1));
          shards = std::max(shards, j.value("shards", 1));
        }
      }
      for (auto& r : t.rows) {
        auto [it, fresh] = id_of.try_emplace(r.index, r.id);
        if (!fresh) {
          if (it->second != r.id)
            throw Error(path + ": case " + std::to_string(r.index) + " is " + r.id + " here but " + it->second +
                        " in " + from[r.index] + ": not shards of one study");
          continue;  // the same case in two shards: keep the first
        }
        from[r.index] = path;
        merged.rows.push_back(std::move(r));
      }
    }
    std::sort(merged.rows.begin(), merged.rows.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
    if (shards > 0 && static_cast<int>(shards_seen.size()) < shards)
      print_warning(fmt::format("{} of {} shards merged; the study is incomplete", shards_seen.size(), shards));
    prepare_output_dir(out_dir, study_layout(), force);
    write_results_csv(merged, out_dir + "/results.csv");
    const std::string summary = write_study_report(merged, name.empty() ? "merged" : name, out_dir);
    std::cout << fmt::format("merged {} directories: {} cases; outputs: {}/results.csv, {}\n", dirs.size(),
                             merged.rows.size(), out_dir, summary);
    return kExitOk;
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitUsage;
  }
}

}  // namespace softservo::host
