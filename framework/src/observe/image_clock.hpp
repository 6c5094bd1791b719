// When an image observer (a video, a window, an observer component's
// overlay) draws a new picture: on every new camera frame, or, without a
// camera, once per 1/fps of loop time. One rule for all of them, so a video
// and a published overlay show the same moments.
#pragma once

#include "run/loop.hpp"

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
    next_t_ = v.t + 1.0 / fps_;
    return true;
  }
  double fps() const { return fps_; }

 private:
  double fps_;
  std::int64_t last_index_ = -1;
  double next_t_ = 0.0;
};

}  // namespace softservo::host
