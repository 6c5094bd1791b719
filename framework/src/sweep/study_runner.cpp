#include "sweep/study_runner.hpp"

#include "report/run_data.hpp"
#include "softservo/error.hpp"
#include "softservo/process.hpp"
#include "sweep/progress_bar.hpp"
#include "util/checked_file.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <deque>
#include <filesystem>
#include <fstream>
#include <optional>
#include <thread>

namespace softservo::host {

namespace {

namespace fs = std::filesystem;

// What is known of one run once it is over (this time or an earlier one).
struct RunRecord {
  std::string failure;  // empty: the run produced its outputs
  double wall_time_s = 0.0;
  std::optional<RunSummary> summary;
};

void make_directory(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw OutputError("cannot write " + dir + ": " + ec.message());
}

std::string case_dir(const SweepOptions& opt, const PlannedRun& r) { return opt.out_dir + "/cases/" + r.id; }

// The first "error: ..." line a failed child printed, for the failure reason.
std::string first_error_line(const std::string& output_file) {
  std::ifstream in(output_file);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("error: ", 0) == 0) return line.substr(7);
  return {};
}

// A finished earlier run of the same resolved pipeline: reused as it is.
std::optional<RunRecord> resumable(const SweepOptions& opt, const PlannedRun& r) {
  const std::string dir = case_dir(opt, r);
  const ReadResult file = try_read_regular_file(dir + "/case.json", kMaxRecordFileBytes, "a case.json");
  if (!file.reason.empty()) return std::nullopt;
  try {
    const auto j = nlohmann::json::parse(file.text);
    if (j.value("config_hash", "") != r.config_hash || !j.value("failure", "").empty()) return std::nullopt;
    RunRecord rec;
    rec.wall_time_s = j.value("wall_time_s", 0.0);
    rec.summary = load_summary(dir);
    return rec;
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable record or outputs: run it again
  }
}

// Why a case's process failed: "" for a run that ended by itself (exit 0,
// or 1 for one that did not converge); else "killed by signal 9 (SIGKILL)",
// "timed out after 30 s", "exit code 2", "cannot start ...".
std::string failure_of(const ChildExit& o) {
  if (!o.timed_out && o.signal == 0 && (o.exit_code == 0 || o.exit_code == 1)) return {};
  return o.describe();
}

// One case as a child process: stdin from /dev/null, its output to a file,
// its own process group; past its timeout SIGTERM (a run then writes its
// outputs, stop reason "interrupted"), and SIGKILL when that has not ended
// it within kGraceS. A case that cannot even start is a failed case, not
// the study's end.
constexpr double kGraceS = 3.0;
struct CaseProcess {
  std::optional<ChildProcess> child;
  ChildExit not_started;
  CaseProcess(const PlannedRun& run, const std::string& output_file) {
    ChildOptions o;
    o.out = ChildStream::file;
    o.err = ChildStream::to_stdout;
    o.output_file = output_file;
    o.timeout_s = run.timeout_s;
    o.grace_s = kGraceS;
    try {
      child = ChildProcess::spawn(run.argv, o);
    } catch (const SpawnError& e) {
      std::ofstream(output_file) << "error: " << e.what() << "\n";
      not_started.exit_code = 127;
    }
  }
  bool poll() { return !child || child->poll(); }
  const ChildExit& outcome() const { return child ? child->exit() : not_started; }
};

// A run that could not write its outputs (a full disk, a file-size limit)
// ended by itself, but its result is not one: it is a failure, so that a
// resumed sweep runs it again once there is room.
bool could_not_write(const std::string& text) { return text.find("cannot write ") != std::string::npos; }

RunRecord finish(const SweepOptions& opt, const PlannedRun& r, const ChildExit& o) {
  const std::string dir = case_dir(opt, r);
  RunRecord rec;
  rec.wall_time_s = o.wall_time_s;
  rec.failure = failure_of(o);
  if (rec.failure.empty()) {
    try {
      rec.summary = load_summary(dir);
      if (could_not_write(rec.summary->stop_reason)) rec.failure = rec.summary->stop_reason;
    } catch (const std::exception& e) {
      rec.failure = "exit code " + std::to_string(o.exit_code) + " without a readable summary.json";
    }
  }
  if (!rec.failure.empty() && o.exit_code >= 0 && !o.timed_out)
    if (auto why = first_error_line(dir + "/output.txt"); !why.empty()) rec.failure += ": " + why;
  const nlohmann::json j{
      {"id", r.id},         {"config_hash", r.config_hash}, {"command", r.command()}, {"exit_code", o.exit_code},
      {"signal", o.signal}, {"timed_out", o.timed_out},     {"failure", rec.failure}, {"wall_time_s", o.wall_time_s}};
  // Whole or not at all: a case.json cut by a full disk would be read as
  // a finished case by the next sweep. OutputError ends the sweep.
  replace_file_atomically(dir + "/case.json", j.dump(2) + "\n");
  return rec;
}

// One row per case that ran, with its oracle twin's time where it has one.
ResultsTable results_of(const Study& study, const StudyPlan& plan, const std::vector<std::optional<RunRecord>>& records,
                        SweepTally& tally) {
  const std::size_t n_cases = plan.cases.size();
  ResultsTable table;
  table.keys = study.columns;
  for (std::size_t i = 0; i < n_cases; ++i) {
    if (!records[i]) continue;  // interrupted before it ran
    const auto& pc = plan.cases[i];
    const StudyCase& c = *pc.study_case;
    const RunRecord& rec = *records[i];
    ResultRow row;
    row.index = c.index;
    row.id = c.id;
    row.group = study.groups[c.group].name;
    row.seed = c.seed ? std::to_string(*c.seed) : "";
    for (const auto& key : study.columns) {
      std::string v;
      for (const auto& o : c.varied)
        if (o.key == key) v = o.value;
      row.values.push_back(v);
    }
    row.command = pc.run.command();
    row.wall_time_s = rec.wall_time_s;
    row.failure = rec.failure;
    if (rec.summary) {
      const auto& s = *rec.summary;
      row.converged = s.converged;
      row.stop_reason = s.stop_reason;
      if (s.converge_time >= 0) row.converge_time_s = s.converge_time;
      if (s.init_time >= 0) row.init_time_s = s.init_time;
      if (s.final_error_norm >= 0) row.final_error_norm = s.final_error_norm;
    } else {
      row.stop_reason = "failed";
    }
    if (pc.twin >= 0) {
      const auto& twin = records[n_cases + static_cast<std::size_t>(pc.twin)];
      if (twin && twin->summary && twin->summary->converge_time > 0) {
        row.oracle_converge_time_s = twin->summary->converge_time;
        if (row.converge_time_s) row.time_ratio = *row.converge_time_s / *row.oracle_converge_time_s;
      }
    }
    table.rows.push_back(std::move(row));
  }
  for (const auto& r : table.rows) {
    if (could_not_write(r.failure) && tally.unwritten++ == 0) tally.first_unwritten = r.id + ": " + r.failure;
    if (!r.failure.empty())
      ++tally.failed;
    else if (r.converged)
      ++tally.converged;
  }
  return table;
}

}  // namespace

namespace {

// The progress of a study's runs as its bar shows it: done (this time or
// an earlier one), converged, failed, and ran this time.
struct StudyProgress {
  ProgressBar bar;
  int done = 0, converged = 0, failed = 0, ran = 0;
  std::chrono::steady_clock::time_point last_draw = std::chrono::steady_clock::now();

  StudyProgress(int total, bool enabled) : bar(total, enabled) {}
  void count(const RunRecord& r) {
    if (!r.failure.empty())
      ++failed;
    else if (r.summary && r.summary->converged)
      ++converged;
  }
  // Redrawn on every finished run, and each second for the ETA.
  void draw(bool any_finished) {
    if (!any_finished && std::chrono::steady_clock::now() - last_draw <= std::chrono::seconds(1)) return;
    bar.update(done, converged, failed, ran);
    last_draw = std::chrono::steady_clock::now();
  }
};

// Runs the queued runs `opt.jobs` at a time until all are over or the user
// interrupts (then every running case is killed), filling `records`.
class CaseScheduler {
 public:
  CaseScheduler(const std::vector<const PlannedRun*>& runs, std::size_t n_cases, const SweepOptions& opt,
                std::vector<std::optional<RunRecord>>& records, SweepTally& tally, StudyProgress& progress)
      : runs_(runs), n_cases_(n_cases), opt_(opt), records_(records), tally_(tally), progress_(progress) {}

  void run(std::deque<std::size_t> queue) {
    queue_ = std::move(queue);
    while ((!queue_.empty() && !stop_requested()) || !running_.empty()) {
      start_ready();
      if (stop_requested()) {
        tally_.interrupted = true;
        running_.clear();  // each ChildProcess kills its process group
        break;
      }
      const bool any = reap_finished();
      progress_.draw(any);
      if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  bool stop_requested() const { return opt_.interrupt && opt_.interrupt->load(); }

 private:
  struct Running {
    std::size_t run;
    CaseProcess child;
  };

  void start_ready() {
    while (!stop_requested() && !queue_.empty() && static_cast<int>(running_.size()) < std::max(1, opt_.jobs)) {
      const std::size_t i = queue_.front();
      queue_.pop_front();
      const std::string dir = case_dir(opt_, *runs_[i]);
      std::error_code ec;
      fs::remove_all(dir, ec);  // no stale outputs of an earlier configuration
      make_directory(dir);
      running_.push_back({i, CaseProcess(*runs_[i], dir + "/output.txt")});
    }
  }

  // True when a run ended.
  bool reap_finished() {
    bool any = false;
    for (auto it = running_.begin(); it != running_.end();) {
      if (!it->child.poll()) {
        ++it;
        continue;
      }
      records_[it->run] = finish(opt_, *runs_[it->run], it->child.outcome());
      progress_.count(*records_[it->run]);
      ++progress_.done;
      ++progress_.ran;
      if (it->run < n_cases_)
        ++tally_.ran;
      else
        ++tally_.twins_ran;
      it = running_.erase(it);
      any = true;
    }
    return any;
  }

  const std::vector<const PlannedRun*>& runs_;
  std::size_t n_cases_;
  const SweepOptions& opt_;
  std::vector<std::optional<RunRecord>>& records_;
  SweepTally& tally_;
  StudyProgress& progress_;
  std::deque<std::size_t> queue_;
  std::vector<Running> running_;
};

// Takes over every run an earlier sweep finished; the others, queued.
std::deque<std::size_t> resume_or_queue(const SweepOptions& opt, const std::vector<const PlannedRun*>& runs,
                                        std::vector<std::optional<RunRecord>>& records) {
  std::deque<std::size_t> queue;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (auto rec = resumable(opt, *runs[i]))
      records[i] = std::move(rec);
    else
      queue.push_back(i);
  }
  return queue;
}

}  // namespace

ResultsTable run_study(const Study& study, const StudyPlan& plan, const SweepOptions& opt, SweepTally& tally) {
  // Cases first, then the twins; one record per run.
  std::vector<const PlannedRun*> runs;
  runs.reserve(plan.cases.size() + plan.twins.size());
  for (const auto& c : plan.cases) runs.push_back(&c.run);
  for (const auto& t : plan.twins) runs.push_back(&t);
  std::vector<std::optional<RunRecord>> records(runs.size());
  const std::size_t n_cases = plan.cases.size();
  tally.cases = static_cast<int>(n_cases);
  tally.twins = static_cast<int>(plan.twins.size());

  make_directory(opt.out_dir + "/cases");
  std::deque<std::size_t> queue = resume_or_queue(opt, runs, records);
  tally.skipped = static_cast<int>(std::count_if(records.begin(), records.begin() + static_cast<long>(n_cases),
                                                 [](const auto& r) { return r.has_value(); }));

  StudyProgress progress(static_cast<int>(runs.size()), opt.progress);
  progress.done = static_cast<int>(runs.size() - queue.size());
  for (const auto& r : records)
    if (r) progress.count(*r);
  progress.bar.update(progress.done, progress.converged, progress.failed, progress.ran);

  CaseScheduler scheduler(runs, n_cases, opt, records, tally, progress);
  scheduler.run(std::move(queue));
  progress.bar.finish();
  // Interrupted with runs not done (also before the first started).
  if (scheduler.stop_requested() &&
      std::any_of(records.begin(), records.end(), [](const auto& r) { return !r.has_value(); }))
    tally.interrupted = true;

  return results_of(study, plan, records, tally);
}

}  // namespace softservo::host
