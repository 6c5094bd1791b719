#include "api/run_core.hpp"

#include "util/output_dir.hpp"

#include <cstdlib>
#include <filesystem>
#include <string>

namespace softservo::host {

namespace {

// A private directory for a run that keeps no files of its own.
std::string temporary_run_dir() {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/softservo-run.XXXXXX";
  if (!::mkdtemp(pattern.data())) throw Error("cannot make a temporary directory for the run's log");
  return pattern;
}

}  // namespace

RunOutcome run_resolved(const PipelineConfig& cfg, const Registry& registry, const RunRequest& req) {
  // Built first: a pipeline that cannot be built must not cost an earlier run (--force).
  Pipeline pipeline = Pipeline::build(cfg, registry);
  return run_built(pipeline, cfg, req);
}

RunOutcome run_built(Pipeline& pipeline, const PipelineConfig& cfg, const RunRequest& req) {
  if (!req.out_dir.empty() && req.prepare_out_dir) prepare_output_dir(req.out_dir, run_layout(), req.force);
  const bool temporary = req.record && req.out_dir.empty();
  RunOptions ro;
  ro.out_dir = temporary ? temporary_run_dir() : req.out_dir;
  ro.clock = req.clock;
  ro.interrupt = req.interrupt;
  ro.quiet = req.quiet;
  RunOutcome out;
  try {
    out.result = run_pipeline(pipeline, cfg, ro);
    if (req.record) out.record = softservo::read_run(ro.out_dir).record;
  } catch (...) {
    if (temporary) std::filesystem::remove_all(ro.out_dir);
    throw;
  }
  if (temporary) std::filesystem::remove_all(ro.out_dir);
  return out;
}

}  // namespace softservo::host
