#include "run/cycle_pacer.hpp"

#include "realtime/deadline_sleep.hpp"

#include <cmath>

namespace softservo::host {

CyclePacer::CyclePacer(bool wall, double period_s, long cycles, long spin_ns)
    : wall_(wall), period_s_(period_s), period_ns_(static_cast<long>(std::llround(period_s * 1e9))), spin_ns_(spin_ns) {
  if (!wall_) return;
  jitter_us_.reserve(static_cast<std::size_t>(cycles));
  clock_gettime(CLOCK_MONOTONIC, &next_);
}

void CyclePacer::wait() {
  if (!wall_) return;
  rt::sleep_until(next_, spin_ns_);
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  const double late = rt::seconds(now) - rt::seconds(next_);
  jitter_us_.push_back(static_cast<float>(std::abs(late) * 1e6));
  if (late > period_s_) ++misses_;
  next_ = rt::add_ns(next_, period_ns_);
}

}  // namespace softservo::host
