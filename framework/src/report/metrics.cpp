#include "report/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace softservo::host {

namespace {

// The columns of group g, entries 0..count-1, looked up once (nullptr where
// the file has none): the loops below run over every row.
std::vector<const std::vector<double>*> columns_of(const RunData& r, LogGroup g, int count) {
  std::vector<const std::vector<double>*> out;
  out.reserve(static_cast<std::size_t>(std::max(count, 0)));
  for (int i = 0; i < count; ++i) out.push_back(r.has(g, i) ? &r.col(g, i) : nullptr);
  return out;
}

// The phase of row t (1, control, where the log has no phase column).
struct Phases {
  const std::vector<double>* col = nullptr;
  double operator()(std::size_t t) const { return col ? (*col)[t] : 1.0; }
};

// The tracked points' image path: the sum of steps between rows where a point
// was valid in both.
double image_path_of(const RunData& r) {
  double path = 0.0;
  const std::size_t n = r.rows();
  for (int j = 0; j < r.size(LogGroup::valid); ++j) {
    const auto& u = r.col(LogGroup::s, 2 * j);
    const auto& v = r.col(LogGroup::s, 2 * j + 1);
    const auto& ok = r.col(LogGroup::valid, j);
    for (std::size_t t = 1; t < n; ++t)
      if (ok[t] > 0.5 && ok[t - 1] > 0.5) path += std::hypot(u[t] - u[t - 1], v[t] - v[t - 1]);
  }
  return path;
}

// The curve of Figs. 8/10 from the first control-phase row on: the
// estimator's own initialisation motion (phase 0) is not the law's path.
void error_plane_path(const RunData& r, const Phases& phases, RunMetrics& m) {
  const std::size_t n = r.rows();
  std::size_t first = 0;
  if (phases.col)
    while (first + 1 < n && (*phases.col)[first] == 0.0) ++first;
  if (r.size(LogGroup::err) < 2) return;
  const auto& e0 = r.col(LogGroup::err, 0);
  const auto& e1 = r.col(LogGroup::err, 1);
  for (std::size_t t = first + 1; t < n; ++t) m.error_path += std::hypot(e0[t] - e0[t - 1], e1[t] - e1[t - 1]);
  m.error_chord = std::hypot(e0.back() - e0[first], e1.back() - e1[first]);
}

// Path length, peak speed and peak command, per axis and of the whole x.
void axis_motion(const RunData& r, RunMetrics& m) {
  const int dof = r.size(LogGroup::x);
  m.axis_path.assign(static_cast<std::size_t>(dof), 0.0);
  m.axis_peak_speed.assign(static_cast<std::size_t>(dof), 0.0);
  m.axis_peak_u.assign(static_cast<std::size_t>(dof), 0.0);
  const auto xs = columns_of(r, LogGroup::x, dof), xdots = columns_of(r, LogGroup::xdot, dof),
             us = columns_of(r, LogGroup::u, dof);
  for (std::size_t t = 0; t < r.rows(); ++t) {
    double step = 0.0, speed = 0.0;
    for (int i = 0; i < dof; ++i) {
      const auto a = static_cast<std::size_t>(i);
      const auto& x = *xs[a];
      if (t > 0) {
        step += std::pow(x[t] - x[t - 1], 2);
        m.axis_path[a] += std::abs(x[t] - x[t - 1]);
      }
      if (xdots[a]) {
        const double v = (*xdots[a])[t];
        speed += v * v;
        m.axis_peak_speed[a] = std::max(m.axis_peak_speed[a], std::abs(v));
      }
      if (us[a]) {
        const double u = std::abs((*us[a])[t]);
        m.peak_u = std::max(m.peak_u, u);
        m.axis_peak_u[a] = std::max(m.axis_peak_u[a], u);
      }
    }
    m.task_path += std::sqrt(step);
    m.peak_speed = std::max(m.peak_speed, std::sqrt(speed));
  }
}

// The initialisation phase's length, its end and the error there.
template <class ErrorNorm>
void init_phase(const RunData& r, const Phases& phases, const ErrorNorm& error_norm, RunMetrics& m) {
  if (!phases.col) return;
  const std::size_t n = r.rows();
  const auto& tcol = r.col(LogGroup::t);
  for (std::size_t t = 0; t < n; ++t)
    if (phases(t) == 0.0) m.init_time += n > 1 ? tcol[1] - tcol[0] : 0.0;
  for (std::size_t t = 1; t < n && m.init_time > 0; ++t)
    if (phases(t - 1) == 0.0 && phases(t) == 1.0) {
      m.init_end = tcol[t];
      m.error_at_init_end = error_norm(t);
      break;
    }
}

// A constant Â (a `fixed` estimator, or a law that ignores it) estimates
// nothing: no flow comparison then.
bool jacobian_estimated(const RunData& r) {
  for (int i = 0; i < r.log.shape().m; ++i)
    for (int j = 0; j < r.log.shape().n && r.has(LogGroup::A, i, j); ++j) {
      const auto& a = r.col(LogGroup::A, i, j);
      if (std::any_of(a.begin(), a.end(), [&](double v) { return v != a.front(); })) return true;
    }
  return false;
}

// Windowed flow comparison over stretches of control-phase rows: the NRMSE of
// the window means of the estimated flow z against the measured η̇.
void flow_comparison(const RunData& r, const Phases& phases, RunMetrics& m) {
  const std::size_t n = r.rows();
  if (!jacobian_estimated(r) || !r.has(LogGroup::z, 0) || !r.has(LogGroup::etadot, 0) || n <= 1) return;
  const auto& tcol = r.col(LogGroup::t);
  const double dt = tcol[1] - tcol[0];
  const std::size_t w = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(kFlowWindow / dt)));
  const int dim = r.size(LogGroup::err);
  const auto zcols = columns_of(r, LogGroup::z, dim), ecols = columns_of(r, LogGroup::etadot, dim);
  double num = 0.0, den = 0.0;
  std::size_t t = 1;
  while (t + w <= n) {
    bool control = true;
    for (std::size_t j = t; j < t + w && control; ++j) control = phases(j) == 1.0;
    if (!control) {
      ++t;
      continue;
    }
    double dz = 0.0, de = 0.0;
    for (std::size_t i = 0; i < zcols.size(); ++i) {
      if (!zcols[i] || !ecols[i]) continue;
      const auto& z = *zcols[i];
      const auto& e = *ecols[i];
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

}  // namespace

RunMetrics compute_metrics(const RunData& r) {
  RunMetrics m;
  m.converged = r.converged;
  m.stop_reason = r.stop_reason;
  m.converge_time = r.converge_time;
  if (r.rows() == 0) return m;
  const int dim = r.size(LogGroup::err);
  for (int i = 0; i < dim; ++i) m.final_error.push_back(r.col(LogGroup::err, i).back());
  const Phases phases{r.has(LogGroup::phase) ? &r.col(LogGroup::phase) : nullptr};
  m.image_path = image_path_of(r);
  error_plane_path(r, phases, m);
  axis_motion(r, m);
  const auto errs = columns_of(r, LogGroup::err, dim);
  const auto error_norm = [&](std::size_t t) {
    double e = 0.0;
    for (const auto* c : errs) e += std::pow((*c)[t], 2);
    return std::sqrt(e);
  };
  m.initial_error = error_norm(0);
  init_phase(r, phases, error_norm, m);
  flow_comparison(r, phases, m);
  return m;
}

}  // namespace softservo::host
