#include "sweep/study_figures.hpp"

#include "report/figures.hpp"
#include "report/gnuplot.hpp"
#include "softservo/error.hpp"
#include "sweep/toml_text.hpp"

#include <fmt/format.h>

#include <fstream>

namespace softservo::host {

namespace {
// A value as an x-axis label: strings without quotes, long tables cut.
std::string label(const std::string& v) {
  std::string s = unquoted(v);
  if (s.size() > 28) s = s.substr(0, 25) + "...";
  for (char& c : s)
    if (c == '"') c = '\'';
  return s;
}
}  // namespace

std::string plot_axis(const AxisStats& a, const std::string& out_dir) {
  const std::string stem = "axis_" + file_stem(a.key);
  const std::string dat = out_dir + "/" + stem + ".dat";
  {
    // One row per value: the label, then per group the rate (%) and the
    // median converge time ('?' where there is none).
    std::ofstream out(dat);
    if (!out) throw Error("cannot write " + dat);
    for (const auto& v : a.values) {
      out << '"' << label(v) << '"';
      for (const auto& g : a.groups) {
        const ValueStats* s = a.find(v, g);
        out << " " << (s ? fmt::format("{:g}", 100.0 * s->rate()) : "?");
        out << " " << (s && s->median_converge_time_s ? fmt::format("{:g}", *s->median_converge_time_s) : "?");
      }
      out << "\n";
    }
  }
  const std::string file = stem + ".png";
  const int n = static_cast<int>(a.values.size());
  std::string script = png_header(std::max(640, 160 + 70 * n * static_cast<int>(a.groups.size())), 720,
                                  out_dir + "/" + file);
  script += "set datafile missing '?'\n"
            "set style data histograms\nset style histogram cluster gap 1\n"
            "set style fill solid 0.85 border -1\nset boxwidth 0.9\n"
            "set key outside right top vertical noenhanced\nset xtics noenhanced\n"
            "set grid noxtics ytics\n";
  script += fmt::format("set multiplot layout 2,1 title '{}' noenhanced\n",
                        gnuplot_quote("convergence per value of " + a.key));
  auto panel = [&](int offset, const char* ylabel, const char* yrange) {
    std::string s = fmt::format("set ylabel '{}'\nset yrange {}\n", ylabel, yrange);
    s += "plot ";
    for (std::size_t g = 0; g < a.groups.size(); ++g)
      s += fmt::format("{}'{}' using {}{} title '{}'", g ? ", " : "", gnuplot_quote(dat), 2 + 2 * g + offset,
                       g == 0 ? ":xtic(1)" : "", gnuplot_quote(a.groups[g]));
    return s + "\n";
  };
  script += "set lmargin 12\n";
  script += panel(0, "converged (%)", "[0:105]");
  script += "set xlabel '" + gnuplot_quote(a.key) + "' noenhanced\n";
  script += panel(1, "median converge time (s)", "[0:*]");
  script += "unset multiplot\n";
  run_gnuplot(script, out_dir + "/" + stem + ".gp");
  return file;
}

}  // namespace softservo::host
