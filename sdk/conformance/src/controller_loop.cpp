#include "controller_loop.hpp"

#include <cmath>
#include <limits>

namespace softservo::conformance::detail {

LoopRun simulate(Controller& law, const Matrix& A, const Matrix& Ahat, const Vector& e0, double seconds,
                 double disturbance) {
  const int m = static_cast<int>(A.rows()), n = static_cast<int>(A.cols());
  law.reset(m);
  Vector x = Vector::Zero(n), eta = e0;  // target η* = 0
  ControlOutput out(m, n);
  LoopRun run;
  run.initial_error = e0;
  const int cycles = static_cast<int>(seconds / kDt);
  double h_prev = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < cycles; ++k) {
    const double t = k * kDt;
    law.update(ControlInput{t, kDt, eta, eta, x, Ahat}, out);
    if (out.u.size() != n || !out.u.allFinite() || !out.p.allFinite() || !std::isfinite(out.energy)) {
      run.finite = false;
      return run;
    }
    if (k == 0) run.h0 = out.energy;
    if (k > 0) run.max_h_increase = std::max(run.max_h_increase, out.energy - h_prev);
    h_prev = out.energy;
    run.max_u = std::max(run.max_u, out.u.cwiseAbs().maxCoeff());
    Vector d = Vector::Zero(m);
    for (int i = 0; i < m; ++i) d(i) = disturbance * std::sin(2 * M_PI * (0.3 + 0.17 * i) * t + i);
    eta += (A * out.u + d) * kDt;
    x += out.u * kDt;
    const double e = eta.norm();
    run.max_error = std::max(run.max_error, e);
    if (k >= cycles / 2) run.max_error_late = std::max(run.max_error_late, e);
    if (e <= 1e-3 * e0.norm()) {
      if (run.settle_time < 0) run.settle_time = t;
    } else {
      run.settle_time = -1.0;
    }
  }
  run.final_error = eta;
  return run;
}

Vector random_error(int m, double norm, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Vector e(m);
  for (int i = 0; i < m; ++i) e(i) = g(rng);
  return e * (norm / e.norm());
}

Vector reachable_error(const Matrix& A, double norm, std::mt19937_64& rng) {
  const Vector e = A * random_error(static_cast<int>(A.cols()), 1.0, rng);
  return e * (norm / e.norm());
}

}  // namespace softservo::conformance::detail
