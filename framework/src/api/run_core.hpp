// How the library runs a resolved pipeline: the components built, the
// output directory prepared, the loop run (run/loop.hpp) and, when asked,
// the per-cycle record read back from the run's log.csv (a run without an
// output directory runs into a private temporary one, removed after).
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
  bool record = false;  // return every cycle (log.csv's values)
  const std::atomic<bool>* interrupt = nullptr;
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
