// segmentation.hpp — which pixels are the object, which the backdrop, and
// which something else (a gripper, an arm: an occluder), for the `contour`
// tracker.
//
// One 8-bit channel of the frame is thresholded:
//   channel     grey, red, green, blue, or an opponent colour: yellow_blue =
//               128 + (R + G)/2 − B (a yellow object on a blue cloth, grey
//               grippers in between), red_green = 128 + (R − G)/2;
//   threshold   given, or Otsu's (the two-class split of the first frame's
//               histogram), then kept for the run (a gripper coming into
//               view must not move it);
//   polarity    bright: the object is above the threshold; dark: below.
// The mask is then closed (pores and dots at the object's edge filled) with
// a square kernel of `close_px`; the tracker opens its object afterwards
// (open(): spurs of noise removed, `open_px`), once the object's holes are
// filled, so that a dot near the edge cannot become a notch.
// The backdrop is the pixels within `backdrop_tolerance` of its level in the
// channel (given, or the median of the first frame's non-object pixels);
// anything neither object nor backdrop is an occluder.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <cstdlib>
#include <string>

namespace softservo::trackers {

struct SegmentationOptions {
  enum class Channel { Grey, Red, Green, Blue, YellowBlue, RedGreen };
  Channel channel = Channel::Grey;
  bool otsu = true;
  int threshold = 128;
  bool bright = true;
  int open_px = 3;
  int close_px = 5;
  int backdrop_level = -1;  // -1: measured on the first frame
  double backdrop_tolerance = 25.0;

  static Channel parse_channel(const std::string& name);  // throws ConfigError("channel", ...)
};

class Segmentation {
 public:
  explicit Segmentation(SegmentationOptions opt = {}) : opt_(opt) {}

  // Sizes the buffers; fixes the threshold (Otsu) and the backdrop level
  // (median) from the first frame when they are not given. Throws Error
  // when the first frame is colourless and the channel needs colour.
  void init(const cv::Mat& first);

  // The channel of `frame`, then the object mask (255 = object). [acquire]
  void segment(const cv::Mat& frame);
  // Opens `region` (a 0/1 or 0/255 mask) in place with the open_px kernel.
  void open(cv::Mat& region) const;

  const cv::Mat& channel() const { return channel_; }
  const cv::Mat& mask() const { return mask_; }
  int threshold() const { return threshold_; }
  int backdrop_level() const { return backdrop_; }
  // Whether pixel (x, y) of the last frame is backdrop / object.
  bool is_backdrop(int x, int y) const {
    return std::abs(static_cast<int>(channel_.ptr<std::uint8_t>(y)[x]) - backdrop_) <= opt_.backdrop_tolerance;
  }
  bool is_object(int x, int y) const { return mask_.ptr<std::uint8_t>(y)[x] != 0; }
  const SegmentationOptions& options() const { return opt_; }

 private:
  void extract(const cv::Mat& frame, cv::Mat& out) const;

  SegmentationOptions opt_;
  int threshold_ = 128, backdrop_ = 0;
  cv::Mat channel_, raw_, mask_, open_kernel_, close_kernel_;
};

}  // namespace softservo::trackers
