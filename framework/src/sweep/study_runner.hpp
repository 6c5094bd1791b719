// Runs a planned study: every case (and oracle twin) as its own child
// process, --jobs at a time, skipping those whose outputs are already there
// for the same resolved configuration, and gathers results.csv's rows.
#pragma once

#include "sweep/case_plan.hpp"
#include "sweep/results_table.hpp"

#include <atomic>
#include <string>

namespace softservo::host {

struct SweepOptions {
  std::string out_dir;
  int jobs = 1;
  bool progress = false;                         // draw the progress bar on stderr
  const std::atomic<bool>* interrupt = nullptr;  // set: stop starting cases, end those running
};

struct SweepTally {
  int cases = 0, ran = 0, skipped = 0, converged = 0, failed = 0;
  int twins = 0, twins_ran = 0;
  bool interrupted = false;
  // Cases whose run could not write its outputs (disk full, file-size
  // limit): failures that a resumed sweep runs again.
  int unwritten = 0;
  std::string first_unwritten;  // "<id>: <failure>" of the first
};

// Each run leaves DIR/cases/<id>/: the run's own outputs (config.toml,
// log.csv, summary.json), output.txt (its stdout and stderr) and case.json
// (the resolved config hash, the command, how the process ended). Returns
// the rows of the cases of the plan, in study order. Throws OutputError when
// the sweep's own record of a case (case.json) cannot be written: the
// cases recorded so far stay resumable.
ResultsTable run_study(const Study& study, const StudyPlan& plan, const SweepOptions& opt, SweepTally& tally);

}  // namespace softservo::host
