// Sleeping to an absolute deadline on CLOCK_MONOTONIC, with an optional spin
// tail: clock_nanosleep until `spin_ns` before the deadline, then busy-wait
// on the clock until it has passed. The spin tail trades CPU for wake-up
// accuracy: it removes the kernel's wake-up latency (timer slack, scheduler
// wake-up, a C-state exit) from the deadline, as long as the early wake-up
// itself is no later than `spin_ns`. It costs spin_ns of CPU every period
// (spin_ns / period of a core) plus that lateness, and on a loaded machine
// the busy-waiting thread can be preempted like any other.
#pragma once

#include <ctime>

namespace softservo::host::rt {

// Returns when CLOCK_MONOTONIC has reached `deadline`. spin_ns <= 0: a plain
// clock_nanosleep (TIMER_ABSTIME, restarted after a signal).
void sleep_until(const timespec& deadline, long spin_ns);

// t + ns, normalised (0 <= tv_nsec < 1e9); ns may be negative.
timespec add_ns(timespec t, long ns);

// Seconds since the clock's epoch.
inline double seconds(const timespec& t) {
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace softservo::host::rt
