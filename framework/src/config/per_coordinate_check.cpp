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

void check_per_coordinate(const PipelineConfig& cfg, int m, int n) {
  for (const auto& table : cfg.tables)
    for (const auto& spec : table.specs) {
      const Value* value = spec.per_coordinate() ? table.params.find(spec.name()) : nullptr;
      if (!value) continue;
      const bool robot = spec.per_robot_coordinate();
      if (robot && n <= 0) continue;  // checked again once the robots have fixed n
      const int want = robot ? n : m;
      const std::size_t entries = count(*value);
      if (entries == 1 || static_cast<int>(entries) == want) continue;
      const std::string what = robot ? "the robots give n = " : "the features give m = ";
      throw LocatedError(table.locate(spec.name()), table.what + " " + spec.name() + " has " + std::to_string(entries) +
                                                        " values; " + what + std::to_string(want) +
                                                        " coordinates (give 1 or " + std::to_string(want) + ")");
    }
}

}  // namespace softservo::host
