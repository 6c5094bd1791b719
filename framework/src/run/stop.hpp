// Why a run ended: a kind (what the caller branches on) plus, for a fault,
// its cause and a human-readable message. summary.json's `stop_reason` text
// ("converged", "timeout", "interrupted", "fault: <message>") is generated
// from it; no code compares that text.
#pragma once

#include <string>

namespace softservo::host {

enum class StopKind {
  None,         // still running
  Converged,    // Δη within tolerance for `settle` s, judged above the noise (convergence_judge.hpp)
  Timeout,      // `duration` of loop time passed
  Interrupted,  // SIGINT / SIGTERM (RunOptions::interrupt)
  Fault,        // a guard tripped or a component failed: robots stopped
};

// Which guard or component a fault stop came from.
enum class FaultCause {
  None,
  Injection,      // a [[faults]] entry could not be made by its component
  Camera,         // the camera stream ended or failed
  Input,          // the camera or the tracker refused its input (softservo/input_fault.hpp)
  NonFinite,      // NaN or Inf in x, s, η, Â or u
  Box,            // x or x + u·δt outside the task-space box
  PointsInvalid,  // used points invalid for longer than max_invalid_time
  Degenerate,     // a feature flagged its input degenerate for longer than max_invalid_time
  Jacobian,       // Â ill-conditioned beyond max_condition
  RobotRefused,   // a robot refused a command
  World,          // the simulated world could not advance
  Exploration,    // the estimator still explored after task.max_explore_time
  Output,         // log.csv could not be written (disk full, ...): the outputs would not be the run
  Progress,       // the control phase stopped making progress and the monitor's actions did not help
};

struct Stop {
  StopKind kind = StopKind::None;
  FaultCause cause = FaultCause::None;
  std::string message;  // faults: "<guard>, <values>"; empty otherwise
  std::string note;     // appended after the reason, e.g. a robot that did not confirm stop()

  static Stop fault(FaultCause cause, std::string message) {
    return Stop{StopKind::Fault, cause, std::move(message), {}};
  }
  bool stopped() const { return kind != StopKind::None; }
  bool is(StopKind k) const { return kind == k; }
  // The stop_reason of summary.json and the result line.
  std::string text() const;
};

const char* to_string(StopKind k);

}  // namespace softservo::host
