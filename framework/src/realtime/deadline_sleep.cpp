#include "realtime/deadline_sleep.hpp"

#include <cerrno>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace softservo::host::rt {

namespace {

constexpr long kNsPerSec = 1'000'000'000L;

bool reached(const timespec& now, const timespec& deadline) {
  return now.tv_sec > deadline.tv_sec || (now.tv_sec == deadline.tv_sec && now.tv_nsec >= deadline.tv_nsec);
}

// Tells the CPU this is a spin-wait (less power, the sibling hyperthread runs on).
inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

}  // namespace

timespec add_ns(timespec t, long ns) {
  t.tv_sec += ns / kNsPerSec;
  t.tv_nsec += ns % kNsPerSec;
  if (t.tv_nsec >= kNsPerSec) {
    t.tv_nsec -= kNsPerSec;
    ++t.tv_sec;
  } else if (t.tv_nsec < 0) {
    t.tv_nsec += kNsPerSec;
    --t.tv_sec;
  }
  return t;
}

void sleep_until(const timespec& deadline, long spin_ns) {
  const timespec wake = spin_ns > 0 ? add_ns(deadline, -spin_ns) : deadline;
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr) == EINTR) {
  }
  if (spin_ns <= 0) return;
  timespec now{};
  for (;;) {
    clock_gettime(CLOCK_MONOTONIC, &now);  // vDSO: no system call
    if (reached(now, deadline)) return;
    cpu_relax();
  }
}

}  // namespace softservo::host::rt
