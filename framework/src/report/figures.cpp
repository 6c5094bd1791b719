#include "report/figures.hpp"

#include "report/gnuplot.hpp"

#include "report/metrics.hpp"
#include "softservo/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

namespace softservo::host {

namespace {

constexpr std::size_t kMaxPoints = 4000;  // per curve: plenty for a PNG

std::size_t stride_of(std::size_t rows) { return std::max<std::size_t>(1, rows / kMaxPoints); }

using Series = std::vector<const std::vector<double>*>;

// t, then `columns` (e.g. every err_i): the series a data file holds.
Series with_time(const RunData& r, Series columns) {
  columns.insert(columns.begin(), &r.col(LogGroup::t));
  return columns;
}
Series group_of(const RunData& r, LogGroup g) {
  Series s;
  for (int i = 0, n = r.size(g); i < n; ++i) s.push_back(&r.col(g, i));
  return s;
}

// Writes the given series (t first) to a whitespace-separated file, each
// divided by its `scale` (1 when absent) and made absolute on request.
void write_columns(const RunData& r, const Series& data, const std::string& path, bool absolute = false,
                   const std::vector<double>& scale = {}) {
  std::ostringstream out;
  const std::size_t n = r.rows(), step = stride_of(n);
  for (std::size_t t = 0; t < n; t += step) {
    for (std::size_t i = 0; i < data.size(); ++i) {
      double v = (*data[i])[t];
      if (i < scale.size() && scale[i] != 0.0) v /= scale[i];
      out << (i ? " " : "") << (absolute && i > 0 ? std::abs(v) : v);
    }
    out << "\n";
  }
  write_figure_data(path, out.str());
}

// A stack of `m` panels sharing the time axis, `h` px high in all: fixed
// margins so every panel's plot area lines up whatever its tic labels, and a
// band under the title for the one legend of the figure (inside a panel it
// would cover the data or the "control starts" label).
struct PanelStack {
  int m, w, h;
  static constexpr int kPanel = 200, kTop = 62, kBottom = 50, kGap = 52;  // px; a gap holds the tic labels
  explicit PanelStack(int panels) : m(panels), w(820), h(kTop + kBottom + panels * kPanel + (panels - 1) * kGap) {}
  std::string begin(const std::string& title) const {
    return fmt::format(
        "set multiplot layout {},1 title '{}' noenhanced margins screen 0.12, screen 0.97, screen {:.4f}, screen "
        "{:.4f} "
        "spacing screen 0, screen {:.4f}\nset autoscale xfix\n",
        m, gnuplot_quote(title), static_cast<double>(kBottom) / h, 1.0 - static_cast<double>(kTop) / h,
        static_cast<double>(kGap) / h);
  }
  // The legend in the band under the title (used by the first panel's plot).
  std::string key() const {
    return fmt::format("set key at screen 0.5, screen {:.4f} center center horizontal samplen 2 spacing 1 width 1\n",
                       1.0 - 42.0 / h);
  }
};

// A dashed vertical line where the estimator's initialisation hands over to
// the control law (none when the run had no initialisation phase); its
// label sits at the top of the panel, where no legend is.
std::string handover_marker(const RunData& r) {
  const RunMetrics m = compute_metrics(r);
  if (m.init_end < 0) return "unset arrow\nunset label\n";
  return fmt::format(
      "set arrow 1 from {0}, graph 0 to {0}, graph 1 nohead dt 2 lw 1.5 lc rgb '#555555' front\n"
      "set style textbox opaque noborder\n"  // the label stays readable over a noisy curve
      "set label 1 'control starts' at {0}, graph 0.93 offset 0.5,0 font ',9' tc rgb '#555555' boxed front\n",
      m.init_end);
}

// One equal-aspect (Δμ, Δν) plot of `group` (runs of one task, or all runs).
std::string trajectory_plot(const std::vector<const RunData*>& group, const std::string& out_dir, bool legend,
                            bool label_by_dir) {
  std::string plots;
  for (const RunData* r : group) {
    const std::string dat = out_dir + "/" + file_stem(r->name) + "_err.dat";
    const bool phased = r->has(LogGroup::phase);
    Series series = with_time(*r, {&r->col(LogGroup::err, 0), &r->col(LogGroup::err, 1)});
    if (phased) series.push_back(&r->col(LogGroup::phase));
    write_columns(*r, series, dat);
    const std::string title = label_by_dir ? std::filesystem::path(r->dir).filename().string() : r->name;
    // The estimator's initialisation motion (phase 0) thin and grey: it is
    // not the control law's path, which is the coloured curve.
    if (phased)
      plots +=
          fmt::format("'{}' using 2:($4 == 0 ? $3 : NaN) with lines lw 1 lc rgb '#aaaaaa' {}, ", gnuplot_quote(dat),
                      legend && r == group.front() ? "title 'estimator initialisation'" : "notitle");
    plots += fmt::format("'{}' using 2:({}$3) with lines lw 2 {} noenhanced, ", gnuplot_quote(dat),
                         phased ? "$4 == 0 ? NaN : " : "",
                         legend ? "title '" + gnuplot_quote(title) + "'" : std::string("notitle"));
    plots +=
        fmt::format("'{}' every ::0::0 using 2:3 with points pt 7 ps 1.2 lc rgb 'black' notitle, ", gnuplot_quote(dat));
  }
  return "plot " + plots + "'+' using (0):(0) every ::0::0 with points pt 6 ps 2.5 lw 2 lc rgb 'red' " +
         (legend ? "title 'target'" : "notitle") + "\n";
}

}  // namespace

bool image_plane(const RunData& r) {
  if (r.size(LogGroup::err) < 2) return false;
  // (Δη₁, Δη₂) is an image-plane error when both are in px (unknown units:
  // assume so, as before units were recorded).
  return r.eta_units.size() < 2 || (r.eta_units[0] == "px" && r.eta_units[1] == "px");
}

std::string file_stem(const std::string& name) {
  std::string s;
  for (char c : name) s += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.') ? c : '_';
  return s.empty() ? "run" : s;
}

std::string plot_error_trajectories(const std::vector<RunData>& runs, const std::string& out_dir,
                                    const std::string& file) {
  // Group the image-plane runs by task, in order of first appearance.
  std::vector<std::pair<std::string, std::vector<const RunData*>>> groups;
  std::size_t total = 0;
  for (const auto& r : runs) {
    if (!image_plane(r)) continue;
    auto it = std::find_if(groups.begin(), groups.end(), [&](const auto& g) { return g.first == r.task; });
    if (it == groups.end())
      groups.push_back({r.task, {&r}});
    else
      it->second.push_back(&r);
    ++total;
  }
  if (groups.empty()) throw Error("no run has two px error coordinates to draw an image-plane trajectory");
  const std::string png = out_dir + "/" + file;
  std::string script;
  // A margin round the data so the target circle at the origin is never cut by the border.
  const std::string axes =
      "set xlabel 'Δμ (px)'\nset ylabel 'Δν (px)'\nset size ratio -1\n"
      "set xzeroaxis lt -1\nset yzeroaxis lt -1\n"
      "set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n";
  if (total <= kRunsPerPanel) {
    std::vector<const RunData*> all;
    for (const auto& g : groups) all.insert(all.end(), g.second.begin(), g.second.end());
    // The legend in columns under the plot, away from the curves and the target.
    script = png_header(800, 700 + 20 * static_cast<int>((all.size() + 2) / 3), png);
    script += "set title 'Image-plane error trajectory (start: black dot, target: red circle at the origin)'\n" + axes +
              "set key outside bottom center horizontal maxcols 3 height 1.5 noenhanced\n";
    script += trajectory_plot(all, out_dir, true, false);
  } else {
    // One small panel per task: a legend of many runs would be illegible.
    const int n = static_cast<int>(groups.size());
    const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
    const int rows = (n + cols - 1) / cols;
    script = png_header(360 * cols, 360 * rows + 40, png);
    script += fmt::format(
        "set multiplot layout {},{} title 'Image-plane error trajectories, one panel per task (start: black dot, "
        "target: red circle)'\n",
        rows, cols);
    script += axes + "set key top left font ',8' noenhanced\nset tics font ',8'\nset xtics rotate by -45\n";
    for (const auto& [task, group] : groups) {
      script += fmt::format("set title '{}' noenhanced font ',10'\n", gnuplot_quote(task));
      // Runs of one task: named by their directory, in a legend only when there are few.
      script += trajectory_plot(group, out_dir, group.size() > 1 && group.size() <= kRunsPerPanel, true);
    }
    script += "unset multiplot\n";
  }
  run_gnuplot(script, out_dir + "/" + file_stem(std::filesystem::path(file).stem().string()) + ".gp", png);
  return file;
}

std::string plot_error_magnitudes(const RunData& r, const std::string& out_dir) {
  const int m = r.size(LogGroup::err);
  if (m == 0) throw Error(r.dir + ": no error columns");
  const std::string stem = file_stem(r.name);
  const std::string dat = out_dir + "/" + stem + "_abs_err.dat";
  write_columns(r, with_time(r, group_of(r, LogGroup::err)), dat, true);
  std::string file = stem + "_errors.png";
  const PanelStack stack(m);
  std::string script = png_header(stack.w, stack.h, out_dir + "/" + file);
  script += stack.begin(r.name + ": magnitude of the error coordinates");
  script += handover_marker(r);
  script += "set yrange [0:*]\n";  // magnitudes: from zero, so the tolerance line is never the bottom axis
  for (int i = 0; i < m; ++i) {
    const auto k = static_cast<std::size_t>(i);
    script += i == 0 ? stack.key() : "unset key\n";
    script += fmt::format("set ylabel '|{}|'\n", gnuplot_quote(r.error_label(i)));
    script += i + 1 == m ? "set xlabel 'time (s)'\n" : "unset xlabel\n";
    script += fmt::format("plot '{}' using 1:{} with lines lw 2 lc rgb '#1f77b4' {}", gnuplot_quote(dat), i + 2,
                          i == 0 ? "title '|Δη_i|'" : "notitle");
    if (k < r.tolerance.size())
      script += fmt::format(", {} with lines dt 3 lw 1.5 lc rgb '#2ca02c' {}", r.tolerance[k],
                            i == 0 ? "title 'tolerance'" : "notitle");
    script += "\n";
  }
  script += "unset multiplot\n";
  run_gnuplot(script, out_dir + "/" + stem + "_errors.gp", out_dir + "/" + file);
  return file;
}

std::string plot_normalised_errors(const RunData& r, const std::string& out_dir) {
  const int m = r.size(LogGroup::err);
  if (m == 0) throw Error(r.dir + ": no error columns");
  const std::string stem = file_stem(r.name);
  const std::string dat = out_dir + "/" + stem + "_norm_err.dat";
  const Series errors = group_of(r, LogGroup::err);
  std::vector<double> scale{1.0};
  for (const auto* e : errors) {
    const double e0 = e->empty() ? 0.0 : std::abs(e->front());
    scale.push_back(e0 > 0 ? e0 : 1.0);  // a coordinate that starts on target is shown unscaled
  }
  write_columns(r, with_time(r, errors), dat, false, scale);
  std::string file = stem + "_normalised.png";
  std::string script = png_header(820, 480 + 18 * ((m + 1) / 2), out_dir + "/" + file);
  script += fmt::format("set title '{}: every error coordinate over its initial magnitude' noenhanced\n",
                        gnuplot_quote(r.name));
  script += "set xlabel 'time (s)'\nset ylabel 'Δη_i(t) / |Δη_i(0)|'\nset xzeroaxis lt -1\nset autoscale xfix\n";
  script += "set key outside bottom center horizontal maxcols 2 height 1.5\n";  // clear of the x label
  script += handover_marker(r);
  std::string plots;
  for (int i = 0; i < m; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const std::string unit = k < r.eta_units.size() ? r.eta_units[k] : "";
    plots += fmt::format("{}'{}' using 1:{} with lines lw 2 title '{}, |Δη_{{{}}}(0)| = {:.3g}{}'", i ? ", " : "",
                         gnuplot_quote(dat), i + 2, gnuplot_quote(r.error_label(i)), i + 1, scale[k + 1],
                         unit.empty() ? "" : " " + gnuplot_quote(unit));
  }
  script += "plot " + plots + "\n";
  run_gnuplot(script, out_dir + "/" + stem + "_normalised.gp", out_dir + "/" + file);
  return file;
}

std::string plot_flow(const RunData& r, const std::string& out_dir) {
  const int m = r.size(LogGroup::z);
  if (m == 0 || r.size(LogGroup::etadot) != m) throw Error(r.dir + ": no flow columns (z, etadot)");
  const std::string stem = file_stem(r.name);
  const std::string dat = out_dir + "/" + stem + "_flow.dat";
  // Means over consecutive windows of kFlowWindow s (the windows of the
  // report's flow NRMSE): one-period differences of a camera slower than the
  // loop are mostly zeros and jumps; the mean over a window is the flow.
  {
    std::ostringstream out;
    const auto& t = r.col(LogGroup::t);
    const std::size_t n = r.rows();
    const double dt = n > 1 ? t[1] - t[0] : 1.0;
    const std::size_t w = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(kFlowWindow / dt)));
    const auto* phase = r.has(LogGroup::phase) ? &r.col(LogGroup::phase) : nullptr;
    for (std::size_t a = 1; a + w <= n; a += w) {
      out << 0.5 * (t[a] + t[a + w - 1]);
      for (int i = 0; i < m; ++i) {
        const auto& e = r.col(LogGroup::etadot, i);
        const auto& z = r.col(LogGroup::z, i);
        double em = 0.0, zm = 0.0;
        for (std::size_t j = a; j < a + w; ++j) {
          em += e[j];
          zm += z[j];
        }
        out << " " << em / static_cast<double>(w) << " " << zm / static_cast<double>(w);
      }
      out << " " << (phase ? (*phase)[a] : 1.0) << "\n";
    }
    write_figure_data(dat, out.str());
  }
  std::string file = stem + "_flow.png";
  const PanelStack stack(m);
  std::string script = png_header(stack.w, stack.h, out_dir + "/" + file);
  script += stack.begin(fmt::format("{}: measured flow dη/dt and estimated flow z = Â dx/dt (eq. 31), {:g} s means",
                                    r.name, kFlowWindow));
  script += handover_marker(r);
  for (int i = 0; i < m; ++i) {
    script += i == 0 ? stack.key() : "unset key\n";
    // A dimensionless η has a flow in 1/s.
    const std::string unit = r.eta_unit(i);
    script +=
        fmt::format("set ylabel 'dη_{{{}}}/dt ({}/s)'\n", i + 1, gnuplot_quote(unit == "dimensionless" ? "1" : unit));
    script += i + 1 == m ? "set xlabel 'time (s)'\n" : "unset xlabel\n";
    script += fmt::format(
        "plot '{0}' using 1:{1} with lines lw 1.5 lc rgb '#888888' {3}, "
        "'{0}' using 1:{2} with lines lw 2 lc rgb '#d62728' {4}\n",
        gnuplot_quote(dat), 2 + 2 * i, 3 + 2 * i, i == 0 ? "title 'measured dη/dt'" : "notitle",
        i == 0 ? "title 'estimated z'" : "notitle");
  }
  script += "unset multiplot\n";
  run_gnuplot(script, out_dir + "/" + stem + "_flow.gp", out_dir + "/" + file);
  return file;
}

}  // namespace softservo::host
