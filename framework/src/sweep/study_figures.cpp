#include "sweep/study_figures.hpp"

#include "report/figures.hpp"
#include "report/gnuplot.hpp"
#include "softservo/error.hpp"
#include "sweep/toml_text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <sstream>
#include <vector>

namespace softservo::host {

namespace {

// The top-level "k = v" items of an inline-table value ("{ a = 1, b = [2, 3] }").
std::vector<std::string> table_items(const std::string& v) {
  std::vector<std::string> items;
  if (v.size() < 2 || v.front() != '{') return items;
  int depth = 0;
  char quote = 0;
  std::string cur;
  for (std::size_t i = 1; i + 1 < v.size(); ++i) {
    const char c = v[i];
    if (quote)
      quote = c == quote ? 0 : quote;
    else if (c == '\'' || c == '"')
      quote = c;
    else if (c == '[' || c == '{')
      ++depth;
    else if (c == ']' || c == '}')
      --depth;
    if (c == ',' && depth == 0 && !quote) {
      items.push_back(cur);
      cur.clear();
      continue;
    }
    cur += c;
  }
  items.push_back(cur);
  for (auto& it : items) {
    const auto a = it.find_first_not_of(' '), b = it.find_last_not_of(' ');
    it = a == std::string::npos ? "" : it.substr(a, b - a + 1);
  }
  return items;
}

// The x-axis labels of an axis's values: strings without quotes, and of
// inline tables only the items that differ between the values (a table of
// five keys that vary in one is labelled by that one).
std::vector<std::string> labels(const std::vector<std::string>& values) {
  std::vector<std::vector<std::string>> items;
  items.reserve(values.size());
  for (const auto& v : values) items.push_back(table_items(v));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::string l;
    if (items[i].empty()) {
      l = unquoted(values[i]);
    } else {
      for (const auto& it : items[i]) {
        bool everywhere = values.size() > 1;
        for (const auto& other : items)
          everywhere = everywhere && std::find(other.begin(), other.end(), it) != other.end();
        if (!everywhere) l += (l.empty() ? "" : ", ") + it;
      }
      if (l.empty()) l = values[i];
    }
    if (l.size() > 32) l = l.substr(0, 29) + "...";
    for (char& c : l)
      if (c == '"') c = '\'';
    out.push_back(l);
  }
  return out;
}

}  // namespace

std::string plot_axis(const AxisStats& a, const std::string& out_dir) {
  const std::string stem = "axis_" + file_stem(a.key);
  const std::string dat = out_dir + "/" + stem + ".dat";
  {
    // One row per value: the label, then per group the rate (%) and the
    // median converge time ('?' where there is none).
    std::ostringstream out;
    const auto names = labels(a.values);
    for (std::size_t i = 0; i < a.values.size(); ++i) {
      const std::string& v = a.values[i];
      out << '"' << names[i] << '"';
      for (const auto& g : a.groups) {
        const ValueStats* s = a.find(v, g);
        out << " " << (s ? fmt::format("{:g}", 100.0 * s->rate()) : "?");
        out << " " << (s && s->median_converge_time_s ? fmt::format("{:g}", *s->median_converge_time_s) : "?");
      }
      out << "\n";
    }
    write_figure_data(dat, out.str());
  }
  std::string file = stem + ".png";
  const int n = static_cast<int>(a.values.size());
  std::string script =
      png_header(std::max(640, 160 + 70 * n * static_cast<int>(a.groups.size())), 720, out_dir + "/" + file);
  script +=
      "set datafile missing '?'\n"
      "set style data histograms\nset style histogram cluster gap 1\n"
      "set style fill solid 0.85 border -1\nset boxwidth 0.9\n"
      "set key outside right top vertical noenhanced\nset xtics noenhanced\n"
      "set grid noxtics ytics\n";
  {
    std::size_t longest = 0;
    for (const auto& l : labels(a.values)) longest = std::max(longest, l.size());
    if (longest * static_cast<std::size_t>(n) > 60) script += "set xtics rotate by -25\nset bmargin 7\n";
  }
  script += fmt::format("set multiplot layout 2,1 title '{}' noenhanced\n",
                        gnuplot_quote("convergence per value of " + a.key));
  // Per group, whether the panel has any value of it: gnuplot refuses a
  // plot whose every point is missing (no case of the group converged).
  auto has = [&](std::size_t g, bool time) {
    for (const auto& v : a.values)
      if (const ValueStats* s = a.find(v, a.groups[g]); s && (!time || s->median_converge_time_s)) return true;
    return false;
  };
  auto panel = [&](bool time, const char* ylabel, const char* yrange) {
    std::string s = fmt::format("set ylabel '{}'\nset yrange {}\n", ylabel, yrange);
    std::string plots;
    for (std::size_t g = 0; g < a.groups.size(); ++g) {
      if (!has(g, time)) continue;
      plots += fmt::format("{}'{}' using {}{} title '{}'", plots.empty() ? "" : ", ", gnuplot_quote(dat),
                           2 + 2 * g + (time ? 1 : 0), plots.empty() ? ":xtic(1)" : "", gnuplot_quote(a.groups[g]));
    }
    if (plots.empty())  // an empty panel that says why
      return s +
             "set label 1 'no case converged' at graph 0.5, 0.5 center\nset xrange [0:1]\nset yrange [0:1]\n"
             "unset xtics\nunset ytics\nplot 2 with lines notitle\nunset label 1\n";
    return s + "plot " + plots + "\n";
  };
  script += "set lmargin 12\n";
  script += panel(false, "converged (%)", "[0:105]");
  script += "set xlabel '" + gnuplot_quote(a.key) + "' noenhanced\n";
  script += panel(true, "median converge time (s)", "[0:*]");
  script += "unset multiplot\n";
  run_gnuplot(script, out_dir + "/" + stem + ".gp", out_dir + "/" + file);
  return file;
}

}  // namespace softservo::host
