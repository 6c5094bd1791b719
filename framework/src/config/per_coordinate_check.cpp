#include "config/per_coordinate_check.hpp"

namespace softservo::host {

void check_per_coordinate(const PipelineConfig& cfg, int m, int n) {
  for (const auto& table : cfg.tables)
    for (const auto& spec : table.specs) {
      if (!spec.per_coordinate() || !table.params.has(spec.name())) continue;
      const bool robot = spec.per_robot_coordinate();
      if (robot && n <= 0) continue;  // checked again once the robots have fixed n
      const int want = robot ? n : m;
      const std::size_t count = table.params.get_doubles(spec.name()).size();
      if (count == 1 || static_cast<int>(count) == want) continue;
      const std::string what = robot ? "the robots give n = " : "the features give m = ";
      throw LocatedError(table.locate(spec.name()), table.what + " " + spec.name() + " has " + std::to_string(count) +
                                                        " values; " + what + std::to_string(want) +
                                                        " coordinates (give 1 or " + std::to_string(want) + ")");
    }
}

}  // namespace softservo::host
