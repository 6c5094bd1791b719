#include "util/unit_format.hpp"

#include <fmt/format.h>

#include <cmath>

namespace softservo::host {

int unit_decimals(const std::string& unit) {
  if (unit == "px") return 2;
  if (unit == "rad" || unit.empty()) return 4;
  if (unit == "m") return 5;
  if (unit == "mm") return 3;
  if (unit == "deg" || unit == "°") return 2;
  return -1;
}

std::string format_in_unit(double v, const std::string& unit) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  const int d = unit_decimals(unit);
  std::string s = d >= 0 ? fmt::format("{:.{}f}", v, d) : fmt::format("{:.4g}", v);
  // "-0.00": a negative value rounded to zero reads as a sign without a number.
  if (s.front() == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

std::string unit_text(const std::string& unit) { return unit.empty() ? "dimensionless" : unit; }

std::string format_grouped(const std::vector<double>& values, const std::vector<std::string>& units,
                           std::size_t max_values, bool name_dimensionless) {
  std::string out;
  std::size_t i = 0;
  while (i < values.size() && i < max_values) {
    const bool known = i < units.size();
    const std::string unit = known ? units[i] : std::string("?");
    std::string group;
    std::size_t j = i;
    for (; j < values.size() && j < max_values && (j < units.size() ? units[j] : std::string("?")) == unit; ++j)
      group += (j > i ? " " : "") + (known ? format_in_unit(values[j], unit) : fmt::format("{:.4g}", values[j]));
    out += (out.empty() ? "" : "  ") + ("[" + group + "]");
    if (known && (!unit.empty() || name_dimensionless)) out += " " + unit_text(unit);
    i = j;
  }
  if (values.size() > max_values) out += " ...";  // ASCII: the overlay's Hershey font has no "…"
  return out;
}

}  // namespace softservo::host
