#include "run/cycle_timer.hpp"

#include <algorithm>
#include <cmath>

namespace softservo::host {

CycleTimer::CycleTimer(bool wall, double period_s, long cycles)
    : wall_(wall), period_us_(static_cast<float>(period_s * 1e6)) {
  samples_us_.reserve(static_cast<std::size_t>(cycles));
}

void CycleTimer::stop() {
  const float us = std::chrono::duration<float, std::micro>(std::chrono::steady_clock::now() - t0_).count();
  samples_us_.push_back(us);
  if (wall_ && us > period_us_) ++overruns_;
}

TimingStats timing_stats(std::vector<float>& samples) {
  TimingStats s;
  if (samples.empty()) return s;
  auto at = [&](double q) {
    const std::size_t k = std::min(samples.size() - 1,
                                   static_cast<std::size_t>(std::lround(q * static_cast<double>(samples.size() - 1))));
    std::nth_element(samples.begin(), samples.begin() + static_cast<long>(k), samples.end());
    return static_cast<double>(samples[k]);
  };
  s.median = at(0.5);
  s.p99 = at(0.99);
  s.max = *std::max_element(samples.begin(), samples.end());
  return s;
}

}  // namespace softservo::host
