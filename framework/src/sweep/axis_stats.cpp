#include "sweep/axis_stats.hpp"

#include <algorithm>

namespace softservo::host {

namespace {
std::optional<double> median(std::vector<double> v) {
  if (v.empty()) return std::nullopt;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
}  // namespace

const ValueStats* AxisStats::find(const std::string& value, const std::string& group) const {
  for (const auto& c : cells)
    if (c.value == value && c.group == group) return &c;
  return nullptr;
}

std::vector<AxisStats> axis_stats(const ResultsTable& t) {
  std::vector<AxisStats> out;
  for (std::size_t k = 0; k < t.keys.size(); ++k) {
    AxisStats a;
    a.key = t.keys[k];
    for (const auto& r : t.rows) {
      const std::string& v = r.values[k];
      if (v.empty()) continue;
      if (std::find(a.values.begin(), a.values.end(), v) == a.values.end()) a.values.push_back(v);
      if (std::find(a.groups.begin(), a.groups.end(), r.group) == a.groups.end()) a.groups.push_back(r.group);
    }
    for (const auto& v : a.values)
      for (const auto& g : a.groups) {
        ValueStats s;
        s.value = v;
        s.group = g;
        std::vector<double> times, ratios;
        for (const auto& r : t.rows) {
          if (r.values[k] != v || r.group != g) continue;
          ++s.cases;
          if (!r.failure.empty()) ++s.failed;
          if (r.converged) {
            ++s.converged;
            if (r.converge_time_s) times.push_back(*r.converge_time_s);
          }
          if (r.time_ratio) ratios.push_back(*r.time_ratio);
        }
        if (s.cases == 0) continue;
        s.median_converge_time_s = median(times);
        s.median_time_ratio = median(ratios);
        a.cells.push_back(std::move(s));
      }
    out.push_back(std::move(a));
  }
  return out;
}

}  // namespace softservo::host
