// The signals of one control cycle, allocated once before the first cycle
// (sizes m, n and k are fixed by then) and overwritten in place every cycle, so
// the stages exchange data without allocating. Names follow the paper.
#pragma once

#include "run/stop.hpp"
#include "softservo/controller.hpp"
#include "softservo/types.hpp"

namespace softservo::host {

// What the loop did with the robots this cycle; logged as `phase`.
enum class Phase { Explore = 0, Control = 1, Hold = 2 };

struct CycleSignals {
  // m feature values, n robot coordinates, k tracked points.
  CycleSignals(int m, int n, int k);

  // ---- clock ----
  long n = 0;      // cycle index
  double t = 0.0;  // loop time n·δt, s

  // ---- measure ----
  Vector x;             // robots' coordinates now, R^n
  PointSet s;           // the measured points (after injected faults and the filter), k
  bool fresh = false;   // s is a new measurement this cycle
  Vector x_meas;        // the x the points were taken at
  double t_meas = 0.0;  // the loop time they were asked for

  // ---- features ----
  bool valid = true;          // every point a feature uses is valid, and no feature is degenerate
  int degenerate = -1;        // index of the first feature that flagged its input degenerate, or -1
  Vector eta;                 // η, R^m
  Matrix feature_jacobian;    // ∂η/∂s stacked, m × 2k (zero where a feature does not use a point)
  Vector err;                 // Δη = η − η*, R^m (held while the points are invalid)
  double invalid_time = 0.0;  // s the used points have been invalid (or degenerate) in a row

  // ---- estimate ----
  Vector deta, dx;         // δη (R^m), δx (R^n) of the last estimator update (zero on a cycle without one)
  Vector etadot, xdot;     // measured flow δη/span (R^m) and rate δx/span (R^n)
  Matrix A;                // Â after this cycle's update (and injected faults), m × n
  Vector z;                // estimated flow Â·ẋ (eq. 31)
  double condition = 1.0;  // cond(Â), from the guard

  // ---- control, guard, command ----
  Phase phase = Phase::Control;
  ControlOutput out;     // the law's (or the exploration's) u, with p, H, near_singular
  bool limited = false;  // the safety layer (or the bound from the test motions' speed) changed u
  double dither = 0.0;   // ‖d‖ of the dither added to the law's command (run/dither.hpp), 0 = none
  int progress = 0;      // the progress monitor's action this cycle (run/progress_monitor.hpp), 0 = none
  Vector u_sent;         // what reached the robots: out.u, or zero on a stop

  Stop stop;  // set by the first stage that stops the run
};

inline CycleSignals::CycleSignals(int m, int n, int k)
    : x(Vector::Zero(n)),
      s(k),
      x_meas(Vector::Zero(n)),
      eta(Vector::Zero(m)),
      feature_jacobian(Matrix::Zero(m, 2 * k)),
      err(Vector::Zero(m)),
      deta(Vector::Zero(m)),
      dx(Vector::Zero(n)),
      etadot(Vector::Zero(m)),
      xdot(Vector::Zero(n)),
      A(Matrix::Zero(m, n)),
      z(Vector::Zero(m)),
      out(m, n),
      u_sent(Vector::Zero(n)) {}

}  // namespace softservo::host
