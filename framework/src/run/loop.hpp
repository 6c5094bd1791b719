// The control loop, in virtual or wall-clock time: set-up, then one
// ControlCycle (run/control_cycle.hpp) per period until a stop (converged /
// timeout / fault / interrupted), then the robots brought to rest and the run
// outputs completed (config.toml, log.csv, summary.json). What a cycle does
// is docs/architecture.md §1; this file only sets it up, paces it and tears
// it down. The outputs are §6 there.
#pragma once

#include "config/pipeline_config.hpp"
#include "run/pipeline.hpp"
#include "run/run_result.hpp"

#include <atomic>
#include <string>

namespace softservo::host {

using Clock = softservo::Clock;

struct RunOptions {
  std::string out_dir;  // empty: no files
  Clock clock = Clock::Virtual;
  // Set (e.g. by a signal handler) to stop with StopKind::Interrupted.
  const std::atomic<bool>* interrupt = nullptr;
  bool quiet = false;
};

// What the pipeline's components are told of the run (Context::clock,
// Context::out_dir): build the pipeline with the options it will run with.
inline RunContext run_context(const RunOptions& opt) { return RunContext{opt.clock, opt.out_dir}; }

// Runs the pipeline to its stop; the pipeline's observers (p.observers) see
// every cycle. Never throws once the first cycle has run: a failure becomes
// a fault stop with the robots stopped and the log complete. Set-up failures
// (a camera that cannot open, a tracker that finds no points) throw Error
// before any command is sent, with every robot that started brought to rest.
RunResult run_pipeline(Pipeline& p, const PipelineConfig& cfg, const RunOptions& opt);

}  // namespace softservo::host
