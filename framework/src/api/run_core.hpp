// The one way the host runs a resolved pipeline: the output directory
// prepared, the components built, the loop run (run/loop.hpp) with the
// caller's observers and, when asked, the in-memory record. softservo::
// Pipeline::run (the library) and `softservo run` (the program, which adds
// its media observers) both come here.
#pragma once

#include "config/pipeline_config.hpp"
#include "plugin/registry.hpp"
#include "run/loop.hpp"
#include "softservo/host.hpp"

#include <atomic>
#include <string>
#include <vector>

namespace softservo::host {

struct RunRequest {
  std::string out_dir;  // empty: no files
  bool force = false;
  // False when the caller prepared out_dir itself, in an order of its own
  // (the program: a --record directory first, which may lie inside it).
  bool prepare_out_dir = true;
  Clock clock = Clock::Virtual;
  bool quiet = false;
  bool record = false;  // keep every cycle in memory
  const std::atomic<bool>* interrupt = nullptr;
  std::vector<CycleObserver*> observers;  // not owned; before the pipeline's own
};

struct RunOutcome {
  RunResult result;
  softservo::Record record;  // empty unless RunRequest::record
};

// Throws before the first command only: OutputError when out_dir cannot be
// prepared or config.toml written (nothing started), Error / LocatedError
// for a component that cannot be built or started.
RunOutcome run_resolved(const PipelineConfig& cfg, const Registry& registry, const RunRequest& req);
// The same with the components built already (the program builds them
// before it prepares any output, and for --pick).
RunOutcome run_built(Pipeline& pipeline, const PipelineConfig& cfg, const RunRequest& req);

}  // namespace softservo::host
