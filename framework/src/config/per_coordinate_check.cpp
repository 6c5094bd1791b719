#include "config/per_coordinate_check.hpp"

namespace softservo::host {

void check_per_coordinate(const PipelineConfig& cfg, int m) {
  for (const auto& table : cfg.tables)
    for (const auto& spec : table.specs) {
      if (!spec.per_coordinate() || !table.params.has(spec.name())) continue;
      const std::size_t n = table.params.get_doubles(spec.name()).size();
      if (n == 1 || static_cast<int>(n) == m) continue;
      throw LocatedError(table.locate(spec.name()), table.what + " " + spec.name() + " has " + std::to_string(n) +
                                                        " values; the features give m = " + std::to_string(m) +
                                                        " coordinates (give 1 or " + std::to_string(m) + ")");
    }
}

}  // namespace softservo::host
