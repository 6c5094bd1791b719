#include "wall_clock.hpp"

#include <chrono>
#include <cmath>

namespace softservo::ros_common {

double wall_now() { return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count(); }

double log_epoch() {
  static const double epoch = std::floor(wall_now());
  return epoch;
}

}  // namespace softservo::ros_common
