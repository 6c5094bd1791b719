// The study's progress on stderr, redrawn in place when stderr is a
// terminal: cases done out of the total, how many converged and failed, and
// the estimated time left.
#pragma once

#include <chrono>
#include <cstdio>

namespace softservo::host {

class ProgressBar {
 public:
  // Draws nothing unless `enabled` (the caller decides: isatty(2)).
  ProgressBar(int total, bool enabled, std::FILE* out = stderr);
  // `ran` counts the runs that did work (a resumed case costs nothing, so
  // the ETA is the time per case actually run).
  void update(int done, int converged, int failed, int ran);
  void finish();  // ends the line

 private:
  int total_;
  bool enabled_;
  std::FILE* out_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace softservo::host
