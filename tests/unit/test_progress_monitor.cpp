// The progress monitor on an angle that crosses its ±π seam: its measured
// change is the sum of wrapped steps, so a right Â is judged right and a
// wrong one wrong, whichever side of the seam η is on.
#include "run/progress_monitor.hpp"

#include <doctest/doctest.h>

#include <cmath>

namespace {

using softservo::Matrix;
using softservo::Vector;
using softservo::host::ProgressAction;
using softservo::host::ProgressMonitor;

// An angle turning at 2π rad/s (it crosses the seam in every 1 s window) while
// the error stays at 60 tolerances: each window is judged on Â alone. Returns
// the number of actions the monitor took in 6 s; `a_hat` is Â (1×1), the
// true ∂η/∂x being +1.
int actions_on_turning_angle(double a_hat) {
  const double dt = 0.004, speed = 2.0 * M_PI;
  softservo::host::ProgressSettings s;
  Vector tol(1), periods(1), dx(1), eta(1), err(1), deta(1);
  tol << 0.005;
  periods << 2.0 * M_PI;
  ProgressMonitor m;
  m.configure(s, tol, periods, dt, true);
  Matrix A(1, 1);
  A << a_hat;
  dx << speed * dt;
  err << 0.3;
  deta.setZero();
  int actions = 0;
  for (int k = 0; k < 1500; ++k) {
    const double t = k * dt;
    eta << std::remainder(speed * t, 2.0 * M_PI);  // in [−π, π]: jumps by 2π at the seam, mid-window
    const ProgressAction a = m.observe(t, A, dx, deta, eta, err, true);
    if (a == ProgressAction::Fault) break;
    if (a != ProgressAction::None) ++actions;
  }
  return actions;
}

}  // namespace

TEST_CASE("an angle crossing its seam: a right estimate is left alone, a wrong sign is acted on") {
  // Differenced plainly, each window held a jump of −2π mid-way: the right Â got β ≈ −0.5, every window
  // bad, 2 actions in 6 s; the wrong sign got none.
  CHECK(actions_on_turning_angle(1.0) == 0);
  CHECK(actions_on_turning_angle(-1.0) > 0);
}
