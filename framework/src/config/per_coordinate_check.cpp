#include "config/per_coordinate_check.hpp"

namespace softservo::host {

namespace {

// How many numbers a per-coordinate value holds (a single number is one).
std::size_t count(const Value& v) {
  if (auto* d = std::get_if<Doubles>(&v)) return d->size();
  if (auto* i = std::get_if<Ints>(&v)) return i->size();
  return 1;
}

}  // namespace

void check_per_coordinate(const PipelineConfig& cfg, int m) {
  for (const auto& table : cfg.tables)
    for (const auto& spec : table.specs) {
      const Value* value = spec.per_coordinate() ? table.params.find(spec.name()) : nullptr;
      if (!value) continue;
      const std::size_t n = count(*value);
      if (n == 1 || static_cast<int>(n) == m) continue;
      throw LocatedError(table.locate(spec.name()), table.what + " " + spec.name() + " has " + std::to_string(n) +
                                                        " values; the features give m = " + std::to_string(m) +
                                                        " coordinates (give 1 or " + std::to_string(m) + ")");
    }
}

}  // namespace softservo::host
