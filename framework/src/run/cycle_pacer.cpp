#include "run/cycle_pacer.hpp"

#include <cerrno>
#include <cmath>

namespace softservo::host {

namespace {

timespec add_ns(timespec t, long ns) {
  t.tv_nsec += ns;
  while (t.tv_nsec >= 1000000000L) {
    t.tv_nsec -= 1000000000L;
    ++t.tv_sec;
  }
  return t;
}

double seconds(const timespec& t) { return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec); }

}  // namespace

CyclePacer::CyclePacer(bool wall, double period_s, long cycles)
    : wall_(wall), period_s_(period_s), period_ns_(static_cast<long>(std::llround(period_s * 1e9))) {
  if (!wall_) return;
  jitter_us_.reserve(static_cast<std::size_t>(cycles));
  clock_gettime(CLOCK_MONOTONIC, &next_);
}

void CyclePacer::wait() {
  if (!wall_) return;
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next_, nullptr) == EINTR) {
  }
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  const double late = seconds(now) - seconds(next_);
  jitter_us_.push_back(static_cast<float>(std::abs(late) * 1e6));
  if (late > period_s_) ++misses_;
  next_ = add_ns(next_, period_ns_);
}

}  // namespace softservo::host
