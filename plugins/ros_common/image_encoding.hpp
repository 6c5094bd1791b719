// sensor_msgs/Image pixels to and from the frames softservo's trackers read
// (8-bit grey or BGR), without cv_bridge, so ROS 1 and ROS 2 accept the same
// encodings and convert them the same way. Plain data: no ROS header.
//
// Encodings (the names of sensor_msgs/image_encodings.h): mono8, 8UC1,
// mono16, 16UC1 (scaled to 8 bits, >> 8), bgr8, rgb8, 8UC3 (taken as bgr),
// bgra8, rgba8, 8UC4 (as bgra), bayer_rggb8, bayer_bggr8, bayer_gbrg8,
// bayer_grbg8 (demosaiced), yuv422 (UYVY) and yuv422_yuy2 (YUYV); 16-bit data
// with is_bigendian set is byte-swapped first.
#pragma once

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <string>
#include <string_view>

namespace softservo::ros_common {

// One received image, as its message has it (the data is not copied).
struct ImageView {
  std::uint32_t width = 0, height = 0, step = 0;
  std::string_view encoding;
  bool big_endian = false;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;  // bytes in data
};

// `want`: "auto" keeps grey images grey (mono8, mono16, 8UC1, 16UC1) and
// converts every other encoding to BGR; "mono8" and "bgr8" force one.
// Writes the frame into `out` (its buffer reused when the size is stable)
// and returns true; false with the reason in `why` for an unknown encoding,
// a step shorter than a row, or data shorter than step × height.
bool decode_image(const ImageView& in, const std::string& want, cv::Mat& out, std::string& why);

// The sensor_msgs/Image encoding of an 8-bit grey or BGR image ("mono8",
// "bgr8"); "" for anything else.
const char* encoding_of(const cv::Mat& image);

}  // namespace softservo::ros_common
