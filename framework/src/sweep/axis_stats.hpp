// Per value of each varied key: how many cases, how many converged, and how
// fast — the numbers of a study's summary table and its figures. Computed
// from results.csv's rows alone, so a merged study gives the same.
#pragma once

#include "sweep/results_table.hpp"

#include <optional>
#include <string>
#include <vector>

namespace softservo::host {

struct ValueStats {
  std::string value;  // TOML text as in results.csv
  std::string group;
  int cases = 0, converged = 0, failed = 0;
  std::optional<double> median_converge_time_s;  // over the converged cases
  std::optional<double> median_time_ratio;       // over the cases that have one
  double rate() const { return cases > 0 ? static_cast<double>(converged) / cases : 0.0; }
};

struct AxisStats {
  std::string key;
  std::vector<std::string> values;  // in order of first appearance
  std::vector<std::string> groups;  // the groups that vary this key
  std::vector<ValueStats> cells;    // one per (value, group) that has cases, value-major
  const ValueStats* find(const std::string& value, const std::string& group) const;
};

// One per key of the table; rows that leave a key at the base pipeline's
// value (an empty cell) do not count for it.
std::vector<AxisStats> axis_stats(const ResultsTable& t);

}  // namespace softservo::host
