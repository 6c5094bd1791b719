#include "realtime/realtime.hpp"

#include "realtime/timer_slack.hpp"

#include <fmt/format.h>

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace softservo::host::rt {

Applied apply_to_this_thread(const host::RealtimeSettings& s) {
  Applied a;
  if (s.priority > 0) {
    sched_param sp{};
    sp.sched_priority = s.priority;
    const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    if (err == 0)
      a.fifo = true;
    else
      a.warnings.push_back(
          fmt::format("warning: SCHED_FIFO priority {} not applied ({}); running with normal scheduling", s.priority,
                      std::strerror(err)));
  }
  if (s.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(s.cpu), &set);
    const int err = s.cpu < CPU_SETSIZE ? pthread_setaffinity_np(pthread_self(), sizeof(set), &set) : EINVAL;
    if (err == 0)
      a.pinned = true;
    else
      a.warnings.push_back(
          fmt::format("warning: could not pin the control thread to CPU {} ({})", s.cpu, std::strerror(err)));
  }
  a.previous_slack_ns = timer_slack_ns();
  a.timer_slack_ns = a.previous_slack_ns;
  if (s.timer_slack_ns > 0) {
    // A thread of a real-time policy reads 0: the kernel gives it no slack at all.
    const long now = set_timer_slack_ns(s.timer_slack_ns);
    if (now >= 0 && now <= s.timer_slack_ns)
      a.timer_slack_ns = now;
    else
      a.warnings.push_back(
          fmt::format("warning: timer slack {} ns not applied (still {} ns); wake-ups may be late by that much",
                      s.timer_slack_ns, a.timer_slack_ns));
  }
  if (s.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0)
      a.locked = true;
    else
      a.warnings.push_back(
          fmt::format("warning: mlockall failed ({}); pages may fault in the loop", std::strerror(errno)));
  }
  return a;
}

void release(const Applied& a) {
  if (a.locked) munlockall();
  if (a.previous_slack_ns > 0 && a.timer_slack_ns != a.previous_slack_ns) set_timer_slack_ns(a.previous_slack_ns);
}

void prefault_stack(std::size_t bytes) {
  // A volatile buffer the compiler cannot elide.
  constexpr std::size_t kMax = 512 * 1024;
  volatile unsigned char buf[kMax];
  for (std::size_t i = 0; i < std::min(bytes, kMax); i += 4096) buf[i] = 0;
  static_cast<void>(buf[0]);  // a volatile read: the stores above are kept
}

}  // namespace softservo::host::rt
