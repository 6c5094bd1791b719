// What the wall-clock loop asks of the operating system: a real-time
// scheduling class, memory that never pages out, a CPU of its own, a timer
// slack of 1 ns (realtime/timer_slack.hpp). Each is
// optional and may be refused (no CAP_SYS_NICE, RLIMIT_MEMLOCK too small, a
// CPU that does not exist); a refusal is one warning line, never a failure —
// the loop still runs, only with less determinism, and its jitter statistics
// say how much.
#pragma once

#include "config/pipeline_config.hpp"

#include <string>
#include <vector>

namespace softservo::host::rt {

struct Applied {
  bool fifo = false, locked = false, pinned = false;
  long timer_slack_ns = -1;           // in effect after apply (read back), -1: unknown
  long previous_slack_ns = -1;        // before: restored by release()
  std::vector<std::string> warnings;  // one line each
};

// Applies `s` to the calling thread (priority, affinity) and the process
// (mlockall). Never throws.
Applied apply_to_this_thread(const host::RealtimeSettings& s);

// Undoes mlockall (munlockall) if it was applied and restores the thread's
// timer slack; the scheduling class stays with the thread, which is about to
// end its run anyway.
void release(const Applied& a);

// Touches `bytes` of stack so its pages are resident before the loop starts
// (with mlockall they then stay so).
void prefault_stack(std::size_t bytes = 256 * 1024);

}  // namespace softservo::host::rt
