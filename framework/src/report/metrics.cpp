#include "report/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace softservo::host {

RunMetrics compute_metrics(const RunData& r) {
  RunMetrics m;
  m.converged = r.converged;
  m.stop_reason = r.stop_reason;
  m.converge_time = r.converge_time;
  const std::size_t n = r.rows();
  if (n == 0) return m;
  const int dim = r.count("err");
  for (int i = 0; i < dim; ++i) m.final_error.push_back(r.col("err" + std::to_string(i)).back());
  const int k = r.count("valid");
  for (int j = 0; j < k; ++j) {
    const auto& u = r.col("s" + std::to_string(2 * j));
    const auto& v = r.col("s" + std::to_string(2 * j + 1));
    const auto& ok = r.col("valid" + std::to_string(j));
    for (std::size_t t = 1; t < n; ++t)
      if (ok[t] > 0.5 && ok[t - 1] > 0.5) m.image_path += std::hypot(u[t] - u[t - 1], v[t] - v[t - 1]);
  }
  // The curve of Figs. 8/10 from the first control-phase row on: the
  // estimator's own initialisation motion (phase 0) is not the law's path.
  std::size_t first = 0;
  if (r.has("phase")) {
    const auto& ph = r.col("phase");
    while (first + 1 < n && ph[first] == 0.0) ++first;
  }
  if (dim >= 2) {
    const auto& e0 = r.col("err0");
    const auto& e1 = r.col("err1");
    for (std::size_t t = first + 1; t < n; ++t) m.error_path += std::hypot(e0[t] - e0[t - 1], e1[t] - e1[t - 1]);
    m.error_chord = std::hypot(e0.back() - e0[first], e1.back() - e1[first]);
  }
  const int dof = r.count("x");
  const bool has_phase = r.has("phase");
  const auto phase = [&](std::size_t t) { return has_phase ? r.col("phase")[t] : 1.0; };
  m.axis_path.assign(static_cast<std::size_t>(dof), 0.0);
  m.axis_peak_speed.assign(static_cast<std::size_t>(dof), 0.0);
  m.axis_peak_u.assign(static_cast<std::size_t>(dof), 0.0);
  for (std::size_t t = 0; t < n; ++t) {
    double step = 0.0, speed = 0.0;
    for (int i = 0; i < dof; ++i) {
      const auto a = static_cast<std::size_t>(i);
      const auto& x = r.col("x" + std::to_string(i));
      if (t > 0) {
        step += std::pow(x[t] - x[t - 1], 2);
        m.axis_path[a] += std::abs(x[t] - x[t - 1]);
      }
      if (r.has("xdot" + std::to_string(i))) {
        const double v = r.col("xdot" + std::to_string(i))[t];
        speed += v * v;
        m.axis_peak_speed[a] = std::max(m.axis_peak_speed[a], std::abs(v));
      }
      if (r.has("u" + std::to_string(i))) {
        const double u = std::abs(r.col("u" + std::to_string(i))[t]);
        m.peak_u = std::max(m.peak_u, u);
        m.axis_peak_u[a] = std::max(m.axis_peak_u[a], u);
      }
    }
    m.task_path += std::sqrt(step);
    m.peak_speed = std::max(m.peak_speed, std::sqrt(speed));
  }
  auto error_norm = [&](std::size_t t) {
    double e = 0.0;
    for (int i = 0; i < dim; ++i) e += std::pow(r.col("err" + std::to_string(i))[t], 2);
    return std::sqrt(e);
  };
  m.initial_error = error_norm(0);
  const auto& tcol = r.col("t");
  if (has_phase) {
    for (std::size_t t = 0; t < n; ++t)
      if (phase(t) == 0.0) m.init_time += n > 1 ? tcol[1] - tcol[0] : 0.0;
    for (std::size_t t = 1; t < n && m.init_time > 0; ++t)
      if (phase(t - 1) == 0.0 && phase(t) == 1.0) {
        m.init_end = tcol[t];
        m.error_at_init_end = error_norm(t);
        break;
      }
  }
  // A constant Â (a `fixed` estimator, or a law that ignores it) estimates
  // nothing: no flow comparison then.
  bool estimated = false;
  for (int i = 0; i < dim * dim && !estimated && r.has("A00"); ++i) {
    const std::string c = "A" + std::to_string(i / dim) + std::to_string(i % dim);
    if (!r.has(c)) break;
    const auto& a = r.col(c);
    estimated = std::any_of(a.begin(), a.end(), [&](double v) { return v != a.front(); });
  }
  // Windowed flow comparison over stretches of control-phase rows.
  if (estimated && r.has("z0") && r.has("etadot0") && n > 1) {
    const double dt = tcol[1] - tcol[0];
    const std::size_t w = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(kFlowWindow / dt)));
    std::vector<double> zs(static_cast<std::size_t>(dim)), es(static_cast<std::size_t>(dim));
    double num = 0.0, den = 0.0;
    std::size_t t = 1;
    while (t + w <= n) {
      bool control = true;
      for (std::size_t j = t; j < t + w && control; ++j) control = phase(j) == 1.0;
      if (!control) {
        ++t;
        continue;
      }
      double dz = 0.0, de = 0.0;
      for (int i = 0; i < dim; ++i) {
        const auto& z = r.col("z" + std::to_string(i));
        const auto& e = r.col("etadot" + std::to_string(i));
        double zm = 0.0, em = 0.0;
        for (std::size_t j = t; j < t + w; ++j) {
          zm += z[j];
          em += e[j];
        }
        zm /= static_cast<double>(w);
        em /= static_cast<double>(w);
        dz += (zm - em) * (zm - em);
        de += em * em;
      }
      num += dz;
      den += de;
      t += w;
    }
    if (den > 0) m.flow_nrmse = std::sqrt(num / den);
  }
  return m;
}

}  // namespace softservo::host
