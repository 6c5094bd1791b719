// `media.video` (`run --video FILE`): the host's overlay — the frame with the
// tracked points, the targets and the error drawn on it — written to a video
// file, one picture per new camera frame (without a camera, 30 per second of
// loop time), from the first picture of the run (on_start) on.
//
// on_cycle copies the overlay into a slot of a PictureWriter (picture_writer.hpp)
// and returns; the writer thread encodes it. In virtual time a full buffer
// makes the loop wait for the encoder, so the video of a simulated run has
// every picture; in wall-clock time the picture is dropped and on_finish
// says how many were (one warning line).
#pragma once

#include "picture_writer.hpp"

#include <softservo/observer.hpp>

#include <opencv2/videoio.hpp>

#include <string>

namespace softservo::media {

class VideoObserver final : public Observer {
 public:
  static std::vector<ParamSpec> params();
  explicit VideoObserver(const Context& ctx);

  bool wants_overlay() const override { return true; }
  void on_start(const ObserverView& view) override;
  void on_cycle(const ObserverView& view) override;
  void on_finish(const ObserverView& view) override;

  // Frames per second of the file: the host draws 30 pictures per second of
  // loop time without a camera (and the simulated camera renders at 30 fps).
  static constexpr double kFps = 30.0;

 private:
  void write(const Picture& p);  // on the writer thread

  std::string name_;  // "[observers[0]] (media.video)", for the warning
  std::string path_;
  PictureWriter writer_;
  cv::VideoWriter video_;  // used by the writer thread only
};

}  // namespace softservo::media
