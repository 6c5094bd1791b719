#include "report/figures.hpp"

#include "report/gnuplot.hpp"
#include "report/metrics.hpp"
#include "softservo/error.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace softservo::host {

namespace {

constexpr std::size_t kMaxPoints = 4000;  // per curve: plenty for a PNG

std::size_t stride_of(std::size_t rows) { return std::max<std::size_t>(1, rows / kMaxPoints); }

// Writes the given columns (t first) to a whitespace-separated file.
void write_columns(const RunData& r, const std::vector<std::string>& cols, const std::string& path,
                   bool absolute = false) {
  std::ofstream out(path);
  if (!out) throw Error("cannot write " + path);
  const std::size_t n = r.rows(), step = stride_of(n);
  std::vector<const std::vector<double>*> data;
  for (const auto& c : cols) data.push_back(&r.col(c));
  for (std::size_t t = 0; t < n; t += step) {
    for (std::size_t i = 0; i < data.size(); ++i) {
      const double v = (*data[i])[t];
      out << (i ? " " : "") << (absolute && i > 0 ? std::abs(v) : v);
    }
    out << "\n";
  }
}

// A dashed vertical line where the estimator's initialisation hands over to
// the control law (none when the run had no initialisation phase).
std::string handover_marker(const RunData& r) {
  const RunMetrics m = compute_metrics(r);
  if (m.init_end < 0) return "unset arrow\nunset label\n";
  return fmt::format(
      "set arrow 1 from {0}, graph 0 to {0}, graph 1 nohead dt 2 lw 1.5 lc rgb '#555555' front\n"
      "set label 1 'control starts' at {0}, graph 0.92 offset 0.5,0 font ',9' tc rgb '#555555' front\n",
      m.init_end);
}

}  // namespace

std::string file_stem(const std::string& name) {
  std::string s;
  for (char c : name) s += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.') ? c : '_';
  return s.empty() ? "run" : s;
}

std::string plot_error_trajectories(const std::vector<RunData>& runs, const std::string& out_dir,
                                    const std::string& file) {
  std::string plots;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& r = runs[i];
    if (!image_plane(r)) continue;
    const std::string dat = out_dir + "/" + file_stem(r.name) + "_err.dat";
    write_columns(r, {"t", "err0", "err1"}, dat);
    plots += fmt::format("{}'{}' using 2:3 with lines lw 2 title '{}' noenhanced, ", plots.empty() ? "" : "",
                         gnuplot_quote(dat), gnuplot_quote(r.name));
    plots += fmt::format("'{}' every ::0::0 using 2:3 with points pt 7 ps 1.2 lc rgb 'black' notitle, ", gnuplot_quote(dat));
  }
  if (plots.empty()) throw Error("no run has two error coordinates to draw an image-plane trajectory");
  const std::string png = out_dir + "/" + file;
  std::string script = png_header(800, 700, png);
  script +=
      "set title 'Image-plane error trajectory (start: black dot, target: origin)'\n"
      "set xlabel 'Δμ (px)'\nset ylabel 'Δν (px)'\nset size ratio -1\nset key outside bottom center horizontal\n"
      "set bmargin 6\n"
      "set xzeroaxis lt -1\nset yzeroaxis lt -1\n"
      "plot " +
      plots + "'+' using (0):(0) every ::0::0 with points pt 6 ps 2.5 lw 2 lc rgb 'red' title 'target'\n";
  run_gnuplot(script, out_dir + "/" + file_stem(std::filesystem::path(file).stem().string()) + ".gp");
  return file;
}

std::string plot_error_magnitudes(const RunData& r, const std::string& out_dir) {
  const int m = r.count("err");
  if (m == 0) throw Error(r.dir + ": no error columns");
  const std::string stem = file_stem(r.name);
  const std::string dat = out_dir + "/" + stem + "_abs_err.dat";
  std::vector<std::string> cols{"t"};
  for (int i = 0; i < m; ++i) cols.push_back("err" + std::to_string(i));
  write_columns(r, cols, dat, true);
  const std::string file = stem + "_errors.png";
  std::string script = png_header(800, 220 * m + 60, out_dir + "/" + file);
  script += fmt::format("set multiplot layout {},1 title '{}: magnitude of the error coordinates' noenhanced\n", m,
                        gnuplot_quote(r.name));
  script += handover_marker(r);
  for (int i = 0; i < m; ++i) {
    script += fmt::format("set ylabel '|{}|'\n", gnuplot_quote(r.error_label(i)));
    script += i + 1 == m ? "set xlabel 'time (s)'\n" : "unset xlabel\n";
    script += fmt::format("plot '{}' using 1:{} with lines lw 2 lc rgb '#1f77b4' notitle\n", gnuplot_quote(dat), i + 2);
  }
  script += "unset multiplot\n";
  run_gnuplot(script, out_dir + "/" + stem + "_errors.gp");
  return file;
}

std::string plot_flow(const RunData& r, const std::string& out_dir) {
  const int m = r.count("z");
  if (m == 0 || r.count("etadot") != m) throw Error(r.dir + ": no flow columns (z, etadot)");
  const std::string stem = file_stem(r.name);
  const std::string dat = out_dir + "/" + stem + "_flow.dat";
  // Means over consecutive windows of kFlowWindow s (the windows of the
  // report's flow NRMSE): one-period differences of a camera slower than the
  // loop are mostly zeros and jumps; the mean over a window is the flow.
  {
    std::ofstream out(dat);
    if (!out) throw Error("cannot write " + dat);
    const auto& t = r.col("t");
    const std::size_t n = r.rows();
    const double dt = n > 1 ? t[1] - t[0] : 1.0;
    const std::size_t w = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(kFlowWindow / dt)));
    const auto* phase = r.has("phase") ? &r.col("phase") : nullptr;
    for (std::size_t a = 1; a + w <= n; a += w) {
      out << 0.5 * (t[a] + t[a + w - 1]);
      for (int i = 0; i < m; ++i) {
        const auto& e = r.col("etadot" + std::to_string(i));
        const auto& z = r.col("z" + std::to_string(i));
        double em = 0.0, zm = 0.0;
        for (std::size_t j = a; j < a + w; ++j) {
          em += e[j];
          zm += z[j];
        }
        out << " " << em / static_cast<double>(w) << " " << zm / static_cast<double>(w);
      }
      out << " " << (phase ? (*phase)[a] : 1.0) << "\n";
    }
  }
  const std::string file = stem + "_flow.png";
  std::string script = png_header(800, 220 * m + 80, out_dir + "/" + file);
  script += fmt::format(
      "set multiplot layout {},1 title '{}: measured flow dη/dt and estimated flow z = Â dx/dt (eq. 31), {:g} s "
      "means' noenhanced\n",
      m, gnuplot_quote(r.name), kFlowWindow);
  script += handover_marker(r);
  for (int i = 0; i < m; ++i) {
    const std::string unit =
        static_cast<std::size_t>(i) < r.eta_units.size() ? r.eta_units[static_cast<std::size_t>(i)] : "η unit";
    script += fmt::format("set ylabel 'dη_{{{}}}/dt ({}/s)'\n", i + 1, gnuplot_quote(unit));
    script += i + 1 == m ? "set xlabel 'time (s)'\n" : "unset xlabel\n";
    script += "set key top left opaque box\n";
    script += fmt::format(
        "plot '{0}' using 1:{1} with lines lw 1.5 lc rgb '#888888' title 'measured dη/dt', "
        "'{0}' using 1:{2} with lines lw 2 lc rgb '#d62728' title 'estimated z'\n",
        gnuplot_quote(dat), 2 + 2 * i, 3 + 2 * i);
  }
  script += "unset multiplot\n";
  run_gnuplot(script, out_dir + "/" + stem + "_flow.gp");
  return file;
}

}  // namespace softservo::host
