// Whether the control phase makes progress (the control stage,
// docs/architecture.md §1; docs/user-guide.md, "Progress").
//
// The law moves the robots by u because Â says that motion reduces Δη. The
// monitor checks, over windows of `[progress] window` seconds of control
// phase, that the measured change of η follows the change Â predicted. At
// each fresh measurement k of the window
//
//   P_k = Σ Â δx (since the window began),   D_k = η_k − η_first
//
// and the least-squares slope β of D on P (measured / predicted along the
// prediction; 1 for a right Â, ≤ 0 for a wrong sign) is judged once it is
// informative: √Σ‖P − P̄‖² above `min_signal` × σ, σ the noise of η from its
// second differences (so β's own noise is below 1/min_signal). A regression
// over the window's samples, not the change between its ends: at 1 px one
// second of a slow motion changes η less than two samples' noise.
//
// A window is *bad* when β is outside [1/max_ratio, max_ratio], the mean
// error over the window (in tolerances) is above twice its tolerance and did
// not decrease since the window before. A run whose error comes down is
// never judged bad, whatever Â says: the monitor acts on a run that does
// not make progress, not on an imperfect estimate.
//
// After `patience` bad windows in a row it acts, at most `max_actions`
// times: the first action asks the estimator to learn Â again
// (softservo::Relearnable: its test motions about the current pose); from
// the second on — and from the first for an estimator that cannot relearn —
// it also multiplies the law's command by `gain_factor`. After the last
// action, `patience` more bad windows are the fault "no progress".
#pragma once

#include "config/pipeline_config.hpp"
#include "softservo/types.hpp"

#include <string>
#include <vector>

namespace softservo::host {

// What the monitor asks of the cycle this cycle (logged as `progress`).
enum class ProgressAction { None = 0, Relearn = 1, LowerGain = 2, RelearnLowerGain = 3, Fault = 4 };

class ProgressMonitor {
 public:
  // The tolerance and the period of each η coordinate (0: not an angle). An
  // angle's change is the sum of its steps, each the short way round, as the
  // estimator and the law take it: crossing its ±π seam is a small step, not
  // a jump of 2π that would spoil both the slope and the noise σ. Allocates
  // everything the loop needs.
  void configure(const ProgressSettings& s, const Vector& tolerance, const Vector& periods, double dt,
                 bool can_relearn);

  // [loop] One control-phase cycle: Â, δx and δη of this cycle's estimator
  // update (zero on a cycle without a fresh measurement), η and Δη.
  ProgressAction observe(double t, MatrixCRef A, VectorCRef dx, VectorCRef deta, VectorCRef eta, VectorCRef err,
                         bool fresh);
  // [loop] A cycle outside the control phase (exploring, holding): the
  // window starts again.
  void pause();

  // [loop] The estimator could not relearn (no initialisation phase): the
  // action lowers the gain instead.
  void relearn_refused();

  // The factor on the law's command (1 until the gain is lowered).
  double gain_scale() const { return gain_scale_; }
  // One action, or the fault, and the window that caused it.
  struct Event {
    double t = 0.0;
    ProgressAction action = ProgressAction::None;
    double slope = 0.0;                         // β, measured / predicted
    double error_start = 0.0, error_end = 0.0;  // mean ‖Δη / tolerance‖ of the window before and of this one
  };
  const std::vector<Event>& events() const { return events_; }
  // "no progress: ..." for the fault stop (allocates: the fault path only).
  std::string fault_message() const;

 private:
  void restart_window();
  bool judge_window();

  ProgressSettings s_;
  bool can_relearn_ = false;
  int window_cycles_ = 1;
  Vector tol_, periods_, predicted_, measured_, eta_start_, eta_prev_, eta_prev2_, scratch_, sum_p_, sum_d_;
  double spp_ = 0.0, spd_ = 0.0;  // Σ ‖P_k‖², Σ P_k·D_k
  double d2_sum_ = 0.0;           // Σ ‖second difference of fresh η‖² in the window
  double error_sum_ = 0.0;        // Σ ‖Δη / tolerance‖ over the window's fresh samples
  double previous_error_ = -1.0;  // the window before's mean error (-1: none)
  int samples_ = 0, d2_count_ = 0, fresh_seen_ = 0, cycles_ = 0, bad_ = 0, actions_ = 0;
  double gain_scale_ = 1.0;
  double last_slope_ = 0.0, last_error_start_ = 0.0, last_error_end_ = 0.0;
  std::vector<Event> events_;
};

const char* to_string(ProgressAction a);

}  // namespace softservo::host
