// One control cycle, every stage of it: measure, features, estimate,
// control, guard, judge, command, record (the log row, then the observers)
// and advance. The stages, what each reads and writes, and what a stop does
// to the ones after it are the table of docs/architecture.md §1.
//
// Each stage is a member function that reads and writes the cycle's signals
// (run/cycle_signals.hpp). A stage that trips a guard or meets a failure
// sets `signals.stop`; the stages after it see the stop and do nothing, so
// no command leaves the host on a cycle that stopped, while `record` still
// logs the cycle and shows it to the observers. Faults are injected at the
// named probe points between the stages (run/fault_injector.hpp).
//
// Everything a stage needs is allocated in the constructor: no stage
// allocates or throws on the normal path (messages are formatted only when a
// fault stops the run).
#pragma once

#include "config/pipeline_config.hpp"
#include "observe/observer_set.hpp"
#include "run/convergence_judge.hpp"
#include "run/csv_log.hpp"
#include "run/cycle_signals.hpp"
#include "run/dither.hpp"
#include "run/fault_injector.hpp"
#include "run/log_schema.hpp"
#include "run/measurement_source.hpp"
#include "run/pipeline.hpp"
#include "run/point_filter.hpp"
#include "run/progress_monitor.hpp"
#include "run/safety.hpp"

#include <atomic>
#include <optional>

namespace softservo::host {

// Where the record stage puts each cycle: a row of log.csv (when the log
// is open) and the observers.
struct CycleRecord {
  CsvLog& log;
  const LogSchema& schema;
  ObserverSet& observers;
};

class ControlCycle {
 public:
  // Configures the safety layer, the fault schedule and the point filter.
  // `sig` holds the set-up's first measurement (x, s). Throws Error when a
  // fault cannot be made in this pipeline.
  ControlCycle(Pipeline& p, const PipelineConfig& cfg, CycleSignals& sig, MeasurementSource& source, CycleRecord record,
               const std::atomic<bool>* interrupt);

  // Set-up, before the first cycle: η and Δη of the first measurement, then
  // the estimator and the controller reset with it. Throws Error when a
  // used point is invalid or η is not finite (nothing commanded yet).
  void prepare();

  // [loop] Cycle n at loop time t = n·δt: every stage in order, measure to
  // advance. Returns with sig.stop set when the run ends.
  void run(long n);

  // The faults armed so far, the time the initialisation phase ended, the
  // time Δη entered the tolerance band for good (converged runs) and the
  // judge, which knows the noise it judged against.
  const FaultInjector& faults() const { return faults_; }
  double init_time() const { return init_time_; }
  std::optional<double> converge_time() const { return entered_; }
  const ConvergenceJudge& judge() const { return judge_; }
  const ProgressMonitor& progress() const { return progress_; }

 private:
  void begin(long n);
  void measure();
  void features();
  void estimate();
  void control();
  void guard();
  void judge();
  void command();
  void record();
  void advance();

  enum class FeaturesOut { Ok, InvalidPoint, Degenerate };
  FeaturesOut eval_features();
  void fault(FaultCause cause, std::string message);
  // The control law's u, then what the progress monitor makes of the cycle.
  void control_law();
  void watch_progress();
  bool running() const { return !sig_.stop.stopped(); }

  Pipeline& p_;
  const PipelineConfig& cfg_;
  CycleSignals& sig_;
  MeasurementSource& source_;
  CycleRecord record_;
  const std::atomic<bool>* interrupt_;
  const double dt_;
  SafetyLayer safety_;
  FaultInjector faults_;
  std::optional<PointFilter> point_filter_;
  ConvergenceJudge judge_;
  ProgressMonitor progress_;
  Dither dither_;
  Relearnable* relearnable_ = nullptr;  // the estimator's, when it has that interface

  // The last pair the estimator saw: δη and δx always span the same two instants.
  Vector eta_prev_, x_meas_prev_;
  double t_meas_prev_ = 0.0;
  Vector u_explore_, zero_;
  double init_time_ = 0.0;
  double explore_start_ = 0.0;  // loop time the current initialisation phase began
  bool controlled_ = false;     // the control phase has begun (a later exploration is a relearning)
  double explore_speed_ = 0.0;  // the largest ‖u‖ the initialisation phase commanded
  std::optional<double> entered_;
  // This cycle's verdict on cond(Â), and whether the estimator was still in
  // its initialisation phase when last asked: a half-built Â is not judged.
  Status conditioning_;
  bool exploring_ = false;
};

}  // namespace softservo::host
