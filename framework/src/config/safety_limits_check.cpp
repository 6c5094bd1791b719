#include "config/safety_limits_check.hpp"

#include <fmt/format.h>

#include <cmath>

namespace softservo::host {

namespace {

const ResolvedTable* safety_table(const PipelineConfig& cfg) {
  for (const auto& t : cfg.tables)
    if (t.what == "[safety]") return &t;
  return nullptr;
}

// One value for all coordinates, or one each.
double at(const std::vector<double>& v, int i) { return v.size() == 1 ? v[0] : v[static_cast<std::size_t>(i)]; }

}  // namespace

void check_safety_limits(const PipelineConfig& cfg, int m) {
  const ResolvedTable* t = safety_table(cfg);
  if (!t) return;
  const SafetySettings& s = cfg.safety;
  const auto finite = [&](const char* key, const std::vector<double>& v) {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!std::isfinite(v[i]))
        throw LocatedError(t->locate(key), fmt::format("[safety] {}: must be finite, got {} (leave the key out for "
                                                       "no limit)",
                                                       key, v[i]));
  };
  finite("max_velocity", s.max_velocity);
  finite("max_acceleration", s.max_acceleration);
  finite("max_invalid_time", {s.max_invalid_time});
  finite("max_condition", {s.max_condition});
  finite("box_min", s.box_min);
  finite("box_max", s.box_max);
  if (s.box_min.empty() || s.box_max.empty()) return;
  for (int i = 0; i < m; ++i)
    if (!(at(s.box_min, i) < at(s.box_max, i)))
      throw LocatedError(t->locate("box_min"), fmt::format("[safety] box_min[{}] = {} is not below box_max[{}] = {}: "
                                                           "the box is empty",
                                                           i, at(s.box_min, i), i, at(s.box_max, i)));
}

}  // namespace softservo::host
