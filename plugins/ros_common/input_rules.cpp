#include "input_rules.hpp"

#include <cstdio>

namespace softservo::ros_common {

const SettingsSpec<StampRules>& StampRules::spec() {
  using S = StampRules;
  static const auto spec = [] {
    SettingsSpec<S> s;
    s.field("max_stamp_age", &S::max_stamp_age)
        .def(1.0)
        .range(0.0, 1e6)
        .unit("s")
        .doc(
            "a message whose header stamp is older than this is refused: fault, zero velocity (0 = not checked; a "
            "stamp of 0 counts as the arrival)");
    s.field("max_stamp_lead", &S::max_stamp_lead)
        .def(0.1)
        .range(0.0, 60.0)
        .unit("s")
        .doc("a message whose header stamp is further than this ahead of this machine's clock is refused");
    return s;
  }();
  return spec;
}

std::string stamp_refusal(const Stamp& stamp, double now, const StampRules& rules) {
  if (stamp.none()) return {};
  char why[160];
  if (stamp.nanosec >= 1000000000u) {
    std::snprintf(why, sizeof why, "header stamp with nanosec %u (not below 10^9)", stamp.nanosec);
    return why;
  }
  const double ahead = stamp.seconds() - now;
  if (ahead > rules.max_stamp_lead) {
    std::snprintf(why, sizeof why, "header stamp %.3f s in the future (max_stamp_lead %g s)", ahead,
                  rules.max_stamp_lead);
    return why;
  }
  if (rules.max_stamp_age > 0 && -ahead > rules.max_stamp_age) {
    std::snprintf(why, sizeof why, "header stamp %.3f s old (max_stamp_age %g s)", -ahead, rules.max_stamp_age);
    return why;
  }
  return {};
}

}  // namespace softservo::ros_common
