// Keeps the wall-clock loop on its period: sleeps to each cycle's absolute
// deadline (no drift), measures how late it woke (jitter) and counts missed
// deadlines. In virtual time it does nothing.
#pragma once

#include <ctime>
#include <vector>

namespace softservo::host {

class CyclePacer {
 public:
  // `cycles`: how many wakes to reserve jitter samples for (no allocation
  // in the loop up to that many).
  CyclePacer(bool wall, double period_s, long cycles);

  // [loop] Wall clock: sleeps until the next deadline and records the wake.
  void wait();

  std::vector<float>& jitter_us() { return jitter_us_; }
  long deadline_misses() const { return misses_; }

 private:
  bool wall_;
  double period_s_;
  long period_ns_;
  timespec next_{};
  std::vector<float> jitter_us_;
  long misses_ = 0;
};

}  // namespace softservo::host
