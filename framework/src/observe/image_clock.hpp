// When an image observer (a video, a window, an observer component's
// overlay) draws a new picture: on every new camera frame, or, without a
// camera, once per 1/fps of loop time. One rule for all of them, so a video
// and a published overlay show the same moments.
#pragma once

#include "run/loop.hpp"

#include <algorithm>
#include <cstdint>

namespace softservo::host {

class ImageClock {
 public:
  explicit ImageClock(double fps = 30.0) : fps_(fps) {}
  // True when this cycle has a picture to draw (and takes note of it).
  bool due(const CycleObserver::View& v) {
    if (v.frame) {
      if (v.frame->index == last_index_) return false;
      last_index_ = v.frame->index;
      return true;
    }
    if (v.t + 1e-9 < next_t_) return false;
    // Ticks on the fps grid, not fps after the cycle that drew: 30 pictures
    // a second of loop time, not one per 9 cycles of 4 ms (27.8 fps). After
    // a gap (the first call, a long cycle) the grid restarts at this cycle.
    next_t_ = std::max(next_t_ + 1.0 / fps_, v.t);
    if (next_t_ <= v.t + 1e-9) next_t_ = v.t + 1.0 / fps_;
    return true;
  }
  double fps() const { return fps_; }

 private:
  double fps_;
  std::int64_t last_index_ = -1;
  double next_t_ = 0.0;
};

}  // namespace softservo::host
