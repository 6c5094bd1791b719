// The numbers a report table shows for one run.
#pragma once

#include "report/run_data.hpp"

#include <vector>

namespace softservo::host {

struct RunMetrics {
  bool converged = false;
  std::string stop_reason;
  double converge_time = -1.0;      // s, < 0: did not converge
  std::vector<double> final_error;  // Δη at the last cycle
  double image_path = 0.0;          // px: Σ_t Σ_j ‖s_j(t+1) − s_j(t)‖ over the valid points used
  double error_path = 0.0;  // Σ_t ‖Δη_{0,1}(t+1) − Δη_{0,1}(t)‖ over the control phase: the curve of Figs. 8/10
  double error_chord = 0.0;  // ‖Δη_{0,1}(end) − Δη_{0,1}(control start)‖: straight-line distance
  double task_path = 0.0;    // x units: Σ_t ‖x(t+1) − x(t)‖ (meaningful when every x_i has one unit)
  double peak_speed = 0.0;   // max_t ‖ẋ‖ (likewise)
  double peak_u = 0.0;       // max_t max_i |u_i|
  // Per x coordinate, for robots whose axes have different units (m, rad):
  std::vector<double> axis_path;        // Σ_t |x_i(t+1) − x_i(t)|
  std::vector<double> axis_peak_speed;  // max_t |ẋ_i|
  std::vector<double> axis_peak_u;      // max_t |u_i|
  // Fig. 9's claim as a number: RMS ‖z̄ − η̄̇‖ / RMS ‖η̄̇‖ over the control
  // phase, where z̄ and η̄̇ are the means of the estimated flow z = Â ẋ and of
  // the measured flow η̇ over consecutive windows of kFlowWindow seconds
  // (< 0: n/a). The same average on both sides: it removes the measurement
  // noise of one-period differences and the steps of a camera slower than
  // the loop (a held frame gives η̇ = 0, the next one a jump), not any lag
  // or error of the estimate.
  double flow_nrmse = -1.0;
  double init_time = 0.0;           // s spent in the estimator's initialisation phase (phase 0)
  double init_end = -1.0;           // s, time of the first control-phase row after phase 0 (< 0: none)
  double error_at_init_end = -1.0;  // ‖Δη‖ then
  double initial_error = 0.0;       // ‖Δη(0)‖
};

constexpr double kFlowWindow = 0.1;  // s

RunMetrics compute_metrics(const RunData& r);

}  // namespace softservo::host
