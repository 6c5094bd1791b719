// When the host draws a new overlay for the observers that want one
// (observer_set.hpp): on every new camera frame, or, without a camera, once
// per 1/fps of loop time. One clock for all of them, so a video, a window
// and a published overlay show the same moments.
#pragma once

#include "softservo/camera.hpp"

#include <algorithm>
#include <cstdint>

namespace softservo::host {

class ImageClock {
 public:
  explicit ImageClock(double fps = 30.0) : fps_(fps) {}
  // True when this cycle has a picture to draw (and takes note of it).
  // `frame`: the camera's current frame (null without a camera); t: loop time.
  bool due(const Frame* frame, double t) {
    if (frame) {
      if (frame->index == last_index_) return false;
      last_index_ = frame->index;
      return true;
    }
    if (t + 1e-9 < next_t_) return false;
    // Ticks on the fps grid, not fps after the cycle that drew: 30 pictures
    // a second of loop time, not one per 9 cycles of 4 ms (27.8 fps). After
    // a gap (the first call, a long cycle) the grid restarts at this cycle.
    next_t_ = std::max(next_t_ + 1.0 / fps_, t);
    if (next_t_ <= t + 1e-9) next_t_ = t + 1.0 / fps_;
    return true;
  }
  double fps() const { return fps_; }

 private:
  double fps_;
  std::int64_t last_index_ = -1;
  double next_t_ = 0.0;
};

}  // namespace softservo::host
