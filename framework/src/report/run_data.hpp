// A finished run read back from its directory (log.csv + summary.json), for
// reports and analyses.
#pragma once

#include "run/log_columns.hpp"

#include <map>
#include <string>
#include <vector>

namespace softservo::host {

// summary.json of a finished run.
struct RunSummary {
  std::string task;
  bool converged = false;
  std::string stop_reason;
  double converge_time = -1.0;     // s, < 0: none
  double time = 0.0;               // s, loop time at the stop
  double wall_time = -1.0;         // s (< 0: unknown)
  double init_time = -1.0;         // s the estimator's initialisation took (< 0: unknown)
  double final_error_norm = -1.0;  // ‖Δη‖ at the stop (< 0: unknown)
};
// Throws Error when dir/summary.json is missing or malformed.
RunSummary load_summary(const std::string& dir);

struct RunData {
  std::string dir;
  std::string name;                  // the task name (or the directory's name); a report may add the directory
  std::string task;                  // the task name as the run recorded it
  std::vector<std::string> columns;  // in file order
  std::map<std::string, std::vector<double>> data;  // column -> values, one per cycle
  LogColumns log;            // what the columns are (m, n, k and the extras, recognised from the header)
  std::string summary_json;  // raw text
  bool converged = false;
  std::string stop_reason;
  double converge_time = -1.0;  // < 0: none
  double time = 0.0;
  double wall_time = -1.0;         // s, from summary.json (< 0: unknown)
  double init_time = -1.0;         // s, from summary.json (< 0: unknown)
  double final_error_norm = -1.0;  // from summary.json (< 0: unknown)
  // Per η coordinate: the feature kind it comes from ("point", "angle", ...)
  // and its unit ("px", "rad", "" = dimensionless), from summary.json
  // (Feature::unit()); for runs older than that, guessed from config.toml
  // for the in-tree features. Empty when unknown.
  std::vector<std::string> eta_kinds, eta_units;
  bool units_known() const { return !eta_units.empty(); }
  // Per x coordinate: the robot's axis unit ("m", "rad"; "" unknown).
  std::vector<std::string> x_units;
  // Per η coordinate: the task tolerance (from config.toml; empty: unknown).
  std::vector<double> tolerance;

  // A column by the schema's name for it (run/log_columns.hpp):
  // col(LogGroup::err, 1), col(LogGroup::A, 0, 1). Throws Error naming the
  // column when the file has none (a log older than the column).
  bool has(LogGroup g, int i = 0, int j = 0) const;
  const std::vector<double>& col(LogGroup g, int i = 0, int j = 0) const;
  // Entries of group g the file holds, 0, 1, ... without a gap:
  // size(LogGroup::err) is m; 0 when the group's columns are absent (Â: m·n
  // when every entry is there, else 0).
  int size(LogGroup g) const;
  // A column by its full name: for the components' "<owner>.<name>" extras.
  bool has(const std::string& c) const { return data.count(c) != 0; }
  const std::vector<double>& col(const std::string& c) const;  // throws Error naming the column
  std::size_t rows() const { return data.empty() ? 0 : data.begin()->second.size(); }
  // The units the log's columns are in, as far as the run recorded them.
  LogUnits units() const { return LogUnits{eta_units, x_units}; }
  // "Δη_{2} point (px)"-style label of coordinate i (1-based in the text).
  std::string error_label(int i) const;
  // The unit of η_i / x_i as a label shows it ("px", "rad", "dimensionless"),
  // `fallback` when unknown.
  std::string eta_unit(int i, const std::string& fallback = "η units") const;
  std::string x_unit(int i, const std::string& fallback = "x units") const;
};

// Throws Error with the file and line on a malformed log. A last line
// without its line break was cut short by a killed run (run/csv_log.hpp)
// and is left out.
RunData load_run(const std::string& dir);

}  // namespace softservo::host
