// Every case of a study checked against the plugins before any case runs,
// and turned into the exact `softservo run` command that runs it.
#pragma once

#include "cli/commands.hpp"
#include "sweep/study.hpp"

#include <string>
#include <vector>

namespace softservo::host {

// One child run: a case or an oracle twin.
struct PlannedRun {
  std::string id;                 // directory name under DIR/cases
  std::string config_hash;        // of the resolved pipeline (overrides applied, defaults filled)
  double timeout_s = 0.0;         // wall seconds before it is ended
  std::vector<std::string> argv;  // the softservo binary and its arguments
  std::string command() const;    // argv as one shell command (quoted where needed)
};

struct PlannedCase {
  const StudyCase* study_case = nullptr;
  PlannedRun run;
  int twin = -1;  // index into StudyPlan::twins, or -1
};

struct StudyPlan {
  std::vector<PlannedCase> cases;  // those of the shard, in study order
  std::vector<PlannedRun> twins;   // one per distinct resolved twin pipeline
};

// Resolves each case of `study` in shard `shard`/`shards` (and its twin)
// exactly as `softservo run` would (the same loader, overrides and checks,
// and the components built as `validate` does), so a bad value fails here
// rather than in the middle of the study. Throws LocatedError at the study
// file's line of the offending value: "study.toml:12:5: case g-1a2b3c4d:
// --set estimator.gain=7: ...". `exe` is the softservo binary, `out_dir` the
// study's output directory (the cases write to out_dir/cases/<id>).
StudyPlan plan_study(const Study& study, const CommonOptions& common, const std::string& exe,
                     const std::string& out_dir, int shard, int shards);

// One argument quoted for a POSIX shell when it needs to be.
std::string shell_quote(const std::string& arg);

}  // namespace softservo::host
