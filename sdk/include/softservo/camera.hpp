// softservo/camera.hpp — a source of images.
#pragma once

#include "softservo/component.hpp"

#include <opencv2/core/mat.hpp>

#include <cstdint>

namespace softservo {

// One image. `image` is 8-bit, 1 channel (grey) or 3 channels (BGR).
struct Frame {
  cv::Mat image;
  double t = 0.0;           // capture time, s (loop clock); strictly increasing
  std::int64_t index = -1;  // frame number from 0; -1 = no frame yet
};

class Camera : public Component {
 public:
  ~Camera() override;

  // Opens the device / file. May allocate and throw Error with a readable
  // reason (e.g. "no camera at /dev/video0").
  virtual void start() = 0;

  // [acquire] Makes `out` the newest frame at loop time t (seconds). A camera
  // slower than the loop keeps returning its last frame (same index). Returns
  // false when the source has ended or failed; the host then stops the run.
  // Reuses out.image's buffer once the size is stable; a decoder may
  // allocate transiently, but the heap must not grow (component.hpp).
  virtual bool grab(double t, Frame& out) = 0;

  // Frame size, valid after start().
  virtual int width() const = 0;
  virtual int height() const = 0;
};

}  // namespace softservo
