// What a run ended with: the content of summary.json (docs/architecture.md §6).
#pragma once

#include "run/stop.hpp"
#include "run/units.hpp"
#include "softservo/types.hpp"

#include <optional>
#include <string>
#include <vector>

namespace softservo::host {

struct TimingStats {
  double median = 0.0, p99 = 0.0, max = 0.0;  // microseconds
};

// The [realtime] requests as they were granted (wall clock; a virtual-clock
// run applies none of them).
struct RealtimeApplied {
  int priority = 0;                 // SCHED_FIFO priority in effect, 0 = normal scheduling
  int cpu = -1;                     // CPU the control thread was pinned to, -1 = none
  bool memory_locked = false;       // mlockall succeeded
  long timer_slack_ns = -1;         // the control thread's timer slack during the loop, -1 = not set (virtual clock)
  long spin_us = 0;                 // spin tail before each deadline
  bool acquisition_thread = false;  // camera + tracker ran on their own thread
};

struct RunResult {
  std::string task;
  int m = 0;                              // feature values (η, Δη)
  int n = 0;                              // robot coordinates (x, u)
  bool converged = false;                 // stop.kind == StopKind::Converged
  Stop stop;                              // why it ended; summary.json's stop_reason is stop.text()
  double time_s = 0.0;                    // loop time at the stop
  std::optional<double> converge_time_s;  // when Δη entered the tolerance band for good
  Vector final_error;                     // Δη at the stop
  double final_error_norm = 0.0;
  long cycles = 0;
  double wall_time_s = 0.0;
  TimingStats cycle_time_us;  // compute time of one cycle
  TimingStats jitter_us;      // |actual − planned| cycle start (wall clock)
  long deadline_misses = 0;
  long overruns = 0;        // wall clock: cycles whose compute time exceeded the period
  int faults_injected = 0;  // [[faults]] entries that fired
  struct ProgressAction {
    double t = 0.0;      // loop time of the action
    std::string action;  // "relearn", "lower_gain", "relearn+lower_gain", "fault"
  };
  std::vector<ProgressAction> progress_actions;  // what the progress monitor did, in order
  double progress_gain_scale = 1.0;              // the factor it left on the law's command
  double init_time_s = 0.0;                      // time spent in the estimator's initialisation phase (≤ time_s)
  std::optional<Vector> noise;  // σ of each η coordinate over the last settle window (none: no full window)
  double noise_window_s = 0.0;  // that window's length
  std::string clock = "virtual";
  bool robots_stopped = true;  // every robot confirmed stop()
  RealtimeApplied realtime;
  RunUnits units;            // of η and x, for reports
  std::string output_error;  // the first output not written completely ("cannot write PATH: why")
};

// Writes summary.json. Throws OutputError (util/checked_file.hpp) if any
// write fails.
void write_summary(const std::string& path, const RunResult& r);
// One line for the terminal.
std::string describe(const RunResult& r);
// A warning line when some coordinate's measured noise exceeds its
// tolerance (convergence then rests on the window mean), else empty.
std::string noise_warning(const RunResult& r, const Vector& tolerance);

}  // namespace softservo::host
