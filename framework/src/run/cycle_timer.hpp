// The time each cycle takes, every stage from measure to advance — the
// observers included (summary.json's cycle_time_us) — and, in wall-clock
// time, the overruns: cycles that took longer than the period, so that the
// next one starts late. Samples are reserved up front: nothing allocates
// in the loop.
#pragma once

#include "run/run_result.hpp"

#include <chrono>
#include <vector>

namespace softservo::host {

class CycleTimer {
 public:
  // `cycles`: how many samples to reserve.
  CycleTimer(bool wall, double period_s, long cycles);

  // [loop] Around one cycle.
  void start() { t0_ = std::chrono::steady_clock::now(); }
  void stop();

  long overruns() const { return overruns_; }
  std::vector<float>& samples_us() { return samples_us_; }

 private:
  bool wall_;
  float period_us_;
  std::chrono::steady_clock::time_point t0_;
  std::vector<float> samples_us_;
  long overruns_ = 0;
};

// Median, 99th percentile and maximum of `samples_us` (reorders them).
TimingStats timing_stats(std::vector<float>& samples_us);

}  // namespace softservo::host
