#include "sweep/study_report.hpp"

#include "softservo/error.hpp"
#include "sweep/axis_stats.hpp"
#include "sweep/study_figures.hpp"
#include "sweep/toml_text.hpp"
#include "util/checked_file.hpp"

#include <fmt/format.h>

namespace softservo::host {

namespace {

std::string opt(const std::optional<double>& x, const char* unit = "") {
  return x ? fmt::format("{:.3g}{}", *x, unit) : "–";
}
// Markdown table cells must not contain '|'.
std::string cell(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace

std::string write_study_report(const ResultsTable& t, const std::string& title, const std::string& out_dir) {
  int converged = 0, failed = 0, ratios = 0;
  for (const auto& r : t.rows) {
    converged += r.converged;
    failed += !r.failure.empty();
    ratios += r.time_ratio.has_value();
  }
  const int n = static_cast<int>(t.rows.size());
  std::string md = fmt::format("# Study: {}\n\n", title);
  md += fmt::format("{} cases: {} converged ({:.0f}%), {} did not, {} failed (crashed, hung or refused to start).\n", n,
                    converged, n ? 100.0 * converged / n : 0.0, n - converged - failed, failed);
  if (ratios > 0) md += fmt::format("{} cases have a time ratio to their oracle twin.\n", ratios);
  md += "\nOne row per case is in `results.csv`; each case's run outputs are in `cases/<id>/`.\n";

  for (const auto& a : axis_stats(t)) {
    if (a.values.empty()) continue;  // a key no case of this table (shard) varies
    md += fmt::format("\n## `{}`\n\n", a.key);
    md += "| value | group | cases | converged | rate | median converge time | median time / oracle |\n";
    md += "|---|---|---|---|---|---|---|\n";
    for (const auto& s : a.cells)
      md += fmt::format("| `{}` | {} | {} | {} | {:.0f}% | {} | {} |\n", cell(s.value), cell(s.group), s.cases,
                        s.converged, 100.0 * s.rate(), opt(s.median_converge_time_s, " s"), opt(s.median_time_ratio));
    const std::string png = plot_axis(a, out_dir);
    md += fmt::format("\n![convergence per value of {}]({})\n", a.key, png);
  }

  auto list_case = [&md](const auto& r, const std::string& why) {
    md += fmt::format("- `{}` (case {}): {}. Reproduce with\n\n  ```sh\n  {}\n  ```\n", r.id, r.index, why, r.command);
  };
  md += "\n## Failures\n\n";
  if (failed == 0) md += "None.\n";
  for (const auto& r : t.rows)
    if (!r.failure.empty()) list_case(r, r.failure);
  // Cases that ran to their end without converging are results, not
  // failures; a researcher still wants each one's reason and command.
  md += "\n## Did not converge\n\n";
  if (n - converged - failed == 0) md += "None.\n";
  for (const auto& r : t.rows)
    if (!r.converged && r.failure.empty()) list_case(r, r.stop_reason);
  std::string path = out_dir + "/summary.md";
  replace_file_atomically(path, md);
  return path;
}

}  // namespace softservo::host
