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

// The largest image accepted: a side of 16384 px, 256 MiB of data (an 8K
// camera's BGRA frame is 127 MiB). Anything larger is refused before a byte
// of it is read.
inline constexpr std::uint32_t kMaxImageSide = 16384;
inline constexpr std::size_t kMaxImageBytes = std::size_t{256} << 20;

// `want`: "auto" keeps grey images grey (mono8, mono16, 8UC1, 16UC1) and
// converts every other encoding to BGR; "mono8" and "bgr8" force one.
// Writes the frame into `out` (its buffer reused when the size is stable)
// and returns true; false with the reason in `why` for an unknown encoding,
// a width or height of 0 or above kMaxImageSide, a step shorter than a row
// or not a whole number of channels, data of another length than step ×
// height (the declared size does not match the data) or above
// kMaxImageBytes, and an odd width for yuv422 (two pixels share a U and a
// V). Never throws.
bool decode_image(const ImageView& in, const std::string& want, cv::Mat& out, std::string& why);

// The sensor_msgs/Image encoding of an 8-bit grey or BGR image ("mono8",
// "bgr8"); "" for anything else.
const char* encoding_of(const cv::Mat& image);

}  // namespace softservo::ros_common
