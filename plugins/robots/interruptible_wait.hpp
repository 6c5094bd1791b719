// The waits of tcp_velocity's start() (server start, connect, retries,
// handshake) obey the host's stop request (Ctrl-C) within 20 ms.
#pragma once

#include <softservo/error.hpp>
#include <softservo/interrupt.hpp>

#include <algorithm>
#include <chrono>
#include <string>
#include <thread>

namespace softservo::robots::detail {

// The host asked to stop while start() waits: give up at once.
inline void throw_if_stop_requested(const char* during) {
  if (stop_requested()) throw Interrupted(std::string("tcp_velocity: interrupted while ") + during);
}

// Sleeps `seconds` in slices of at most 20 ms, giving up when the host asks to stop.
inline void interruptible_sleep(double seconds, const char* during) {
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    throw_if_stop_requested(during);
    const double left = seconds - std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (left <= 0) return;
    std::this_thread::sleep_for(std::chrono::duration<double>(std::min(left, 0.02)));
  }
}

}  // namespace softservo::robots::detail
