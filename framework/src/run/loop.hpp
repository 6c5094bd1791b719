// The control loop, in virtual or wall-clock time: set-up, then one
// ControlCycle (run/control_cycle.hpp) per period until a stop (converged /
// timeout / fault / interrupted), then the robots brought to rest and the run
// outputs completed (config.toml, log.csv, summary.json). The stages are
// docs/architecture.md §1, the outputs §6 there.
#pragma once

#include "config/pipeline_config.hpp"
#include "run/cycle_signals.hpp"
#include "run/pipeline.hpp"
#include "run/run_result.hpp"

#include <atomic>
#include <string>
#include <vector>

namespace softservo::host {

enum class Clock { Virtual, Wall };

// Sees every cycle after the command was sent: for video, recording and
// display, and (observe/component_observer.hpp) the pipeline's
// [[observers]] components. Called from the control loop, so on_cycle()
// must be quick; it may allocate (observers are opt-in tools, not part of
// the real-time path).
class CycleObserver {
 public:
  virtual ~CycleObserver() = default;
  struct View {
    double t;
    const Frame* frame;  // nullptr without a camera
    const PointSet& s;
    VectorCRef eta, error, target, u;
    const Pipeline& pipeline;
    const CycleSignals& signals;  // the whole cycle (x, Â, p, H, phase, ...)
    long cycle;                   // n; -1 in on_start
    const char* stop_reason;      // on_finish: summary.json's stop_reason; "" before
  };
  // An observer that reads View::frame keeps the camera and tracker in the
  // control thread (wall clock), where the frame is safe to read; one that
  // never does lets them run on their own thread (View::frame is then null).
  virtual bool needs_frame() const { return true; }
  virtual void on_start(const View&) {}
  virtual void on_cycle(const View&) = 0;
  virtual void on_finish(const View&) {}
};

struct RunOptions {
  std::string out_dir;  // empty: no files
  Clock clock = Clock::Virtual;
  // Set (e.g. by a signal handler) to stop with StopKind::Interrupted.
  const std::atomic<bool>* interrupt = nullptr;
  bool quiet = false;
  std::vector<CycleObserver*> observers;  // not owned
};

// Runs the pipeline to its stop. Never throws once the first cycle has run:
// a failure becomes a fault stop with the robots stopped and the log
// complete. Set-up failures (a camera that cannot open, a tracker that finds
// no points) throw Error before any command is sent.
RunResult run_pipeline(Pipeline& p, const PipelineConfig& cfg, const RunOptions& opt);

}  // namespace softservo::host
