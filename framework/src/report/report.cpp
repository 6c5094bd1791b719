#include "report/report.hpp"

#include "report/figures.hpp"
#include "report/metrics.hpp"
#include "softservo/error.hpp"
#include "util/checked_file.hpp"
#include "util/unit_format.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace softservo::host {

namespace {

std::string number(double x, const char* fmt_spec = "{:.3g}") {
  return std::isfinite(x) ? fmt::format(fmt::runtime(fmt_spec), x) : "–";
}

std::string table(const RunData& r, const RunMetrics& m) {
  std::string err;
  for (std::size_t i = 0; i < m.final_error.size(); ++i) err += (i ? ", " : "") + number(m.final_error[i]);
  std::string s;
  s += "| quantity | value |\n|---|---|\n";
  s += fmt::format("| converged | {} ({}) |\n", m.converged ? "yes" : "no", m.stop_reason);
  s += fmt::format("| time to converge | {} |\n", m.converge_time >= 0 ? number(m.converge_time) + " s" : "–");
  s += fmt::format("| run time | {} s |\n", number(r.time));
  if (r.wall_time >= 0) s += fmt::format("| wall time | {} s |\n", number(r.wall_time));
  if (m.init_time > 0)
    s += fmt::format("| estimator initialisation (phase 0) | {} s, ‖Δη‖ {} → {} |\n", number(m.init_time),
                     number(m.initial_error), number(m.error_at_init_end));
  if (r.units_known())
    s += fmt::format("| final error Δη | {} |\n", format_grouped(m.final_error, r.eta_units, 64, true));
  else
    s += fmt::format("| final error Δη | [{}] |\n", err);
  s += fmt::format("| path length in the image (all tracked points) | {} px |\n", number(m.image_path));
  if (m.error_path > 0 && image_plane(r))
    s += fmt::format("| error-plane path (Δη₁, Δη₂) / straight line, control phase | {} / {} (ratio {}) |\n",
                     number(m.error_path), number(m.error_chord),
                     number(m.error_chord > 0 ? m.error_path / m.error_chord : 0.0));
  // In the robots' axis units: one norm when every axis has the same unit,
  // else one value per axis (a norm over m and rad means nothing).
  const int dof = r.size(LogGroup::x);
  bool one_unit = true;
  for (int i = 1; i < dof; ++i) one_unit = one_unit && r.x_unit(i) == r.x_unit(0);
  if (one_unit || dof == 0) {
    const std::string u = r.x_unit(0);
    s += fmt::format("| path length in task space | {} {} |\n", number(m.task_path), u);
    s += fmt::format("| peak speed ‖ẋ‖ | {} {}/s |\n", number(m.peak_speed), u);
    s += fmt::format("| peak \\|u_i\\| | {} {}/s |\n", number(m.peak_u), u);
  } else {
    auto per_axis = [&](const std::vector<double>& v, const char* per) {
      std::string out;
      for (int i = 0; i < dof; ++i)
        out += fmt::format("{}{} {}{}", i ? ", " : "", number(v[static_cast<std::size_t>(i)]), r.x_unit(i), per);
      return out;
    };
    s += fmt::format("| path length per axis Σ\\|Δx_i\\| | {} |\n", per_axis(m.axis_path, ""));
    s += fmt::format("| peak speed per axis \\|ẋ_i\\| | {} |\n", per_axis(m.axis_peak_speed, "/s"));
    s += fmt::format("| peak \\|u_i\\| per axis | {} |\n", per_axis(m.axis_peak_u, "/s"));
  }
  if (m.flow_nrmse >= 0)
    s += fmt::format("| flow error RMS‖z − η̇‖ / RMS‖η̇‖ (control phase, {:g} s means) | {} |\n", kFlowWindow,
                     number(m.flow_nrmse));
  return s;
}

}  // namespace

std::string write_report(const std::vector<std::string>& run_dirs, const std::string& out_dir) {
  std::filesystem::create_directories(out_dir);
  std::vector<RunData> runs;
  for (const auto& d : run_dirs) {
    runs.push_back(load_run(d));
    // A header and no row: the run stopped before its first cycle ended.
    if (runs.back().rows() == 0) throw Error(d + "/log.csv holds no cycle: nothing to report");
  }
  // Runs of the same task (e.g. one config with several --set) are told apart by directory.
  std::vector<long> same;
  same.reserve(runs.size());
  for (const auto& r : runs)
    same.push_back(std::count_if(runs.begin(), runs.end(), [&](const RunData& o) { return o.name == r.name; }));
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (same[i] > 1) runs[i].name += " (" + std::filesystem::path(runs[i].dir).filename().string() + ")";
  std::string md = "# softservo report\n\n";
  // One line per run, for comparing them at a glance.
  md +=
      "| run | converged | time to converge (s) | init (s) | error-plane path ratio | flow NRMSE | wall time (s) "
      "|\n|---|---|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    const RunMetrics m = compute_metrics(r);
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", r.name, m.converged ? "yes" : "no",
                      m.converge_time >= 0 ? number(m.converge_time) : "–", m.init_time > 0 ? number(m.init_time) : "–",
                      image_plane(r) && m.error_chord > 0 ? number(m.error_path / m.error_chord) : "–",
                      m.flow_nrmse >= 0 ? number(m.flow_nrmse) : "–", r.wall_time >= 0 ? number(r.wall_time) : "–");
  }
  md += "\n";
  bool any_planar = false;
  for (const auto& r : runs) any_planar |= image_plane(r);
  if (any_planar) {
    const auto png = plot_error_trajectories(runs, out_dir);
    md += "## Image-plane error trajectories\n\n![error trajectories](" + png + ")\n\n";
  }
  for (const auto& r : runs) {
    const RunMetrics m = compute_metrics(r);
    md += "## " + r.name + "\n\n`" + r.dir + "`\n\n" + table(r, m) + "\n";
    md += "![errors](" + plot_error_magnitudes(r, out_dir) + ")\n\n";
    // Not an image point: all coordinates on one axis, normalised (their units differ).
    if (!image_plane(r) || r.size(LogGroup::err) > 2)
      md += "![normalised errors](" + plot_normalised_errors(r, out_dir) + ")\n\n";
    // Only where Â was estimated (a constant Â has no flow to compare).
    if (r.size(LogGroup::z) > 0 && m.flow_nrmse >= 0) md += "![flow](" + plot_flow(r, out_dir) + ")\n\n";
  }
  std::string path = out_dir + "/report.md";
  write_whole_file(path, md);
  return path;
}

}  // namespace softservo::host
