#include "api/run_core.hpp"

#include "api/record_observer.hpp"
#include "util/output_dir.hpp"

#include <cmath>
#include <memory>
#include <optional>

namespace softservo::host {

namespace {
long planned_rows(const PipelineConfig& cfg) {
  const double rows = std::ceil(cfg.task.duration / cfg.task.period) + 1;
  return rows < 1e7 ? static_cast<long>(rows) : 10'000'000L;
}
}  // namespace

RunOutcome run_resolved(const PipelineConfig& cfg, const Registry& registry, const RunRequest& req) {
  // Built first: a pipeline that cannot be built must not cost an earlier run (--force).
  Pipeline pipeline = Pipeline::build(cfg, registry);
  return run_built(pipeline, cfg, req);
}

RunOutcome run_built(Pipeline& pipeline, const PipelineConfig& cfg, const RunRequest& req) {
  if (!req.out_dir.empty() && req.prepare_out_dir) prepare_output_dir(req.out_dir, run_layout(), req.force);
  RunOptions ro;
  ro.out_dir = req.out_dir;
  ro.clock = req.clock;
  ro.interrupt = req.interrupt;
  ro.quiet = req.quiet;
  ro.observers = req.observers;
  std::optional<RecordObserver> record;
  if (req.record) ro.observers.push_back(&record.emplace(planned_rows(cfg)));
  RunOutcome out;
  out.result = run_pipeline(pipeline, cfg, ro);
  if (record) {
    const RunUnits& u = out.result.units;
    out.record = record->take(LogUnits{u.eta_units, u.x_units});
  }
  return out;
}

}  // namespace softservo::host
