#include "image_encoding.hpp"

#include <opencv2/imgproc.hpp>

#include <cstring>

namespace softservo::ros_common {

namespace {

struct Layout {
  int type;        // the message's pixels as a cv::Mat type
  int to_grey;     // cvtColor code to grey, -1 = none needed, -2 = scale 16 to 8 bits
  int to_bgr;      // cvtColor code to BGR, -1 = none needed
  bool grey_like;  // "auto" keeps it grey
};

bool layout_of(std::string_view e, Layout& l) {
  using namespace cv;
  if (e == "mono8" || e == "8UC1") return l = {CV_8UC1, -1, COLOR_GRAY2BGR, true}, true;
  if (e == "mono16" || e == "16UC1") return l = {CV_16UC1, -2, COLOR_GRAY2BGR, true}, true;
  if (e == "bgr8" || e == "8UC3") return l = {CV_8UC3, COLOR_BGR2GRAY, -1, false}, true;
  if (e == "rgb8") return l = {CV_8UC3, COLOR_RGB2GRAY, COLOR_RGB2BGR, false}, true;
  if (e == "bgra8" || e == "8UC4") return l = {CV_8UC4, COLOR_BGRA2GRAY, COLOR_BGRA2BGR, false}, true;
  if (e == "rgba8") return l = {CV_8UC4, COLOR_RGBA2GRAY, COLOR_RGBA2BGR, false}, true;
  // OpenCV names a Bayer pattern by its second row: ROS's rggb is OpenCV's BG.
  if (e == "bayer_rggb8") return l = {CV_8UC1, COLOR_BayerBG2GRAY, COLOR_BayerBG2BGR, false}, true;
  if (e == "bayer_bggr8") return l = {CV_8UC1, COLOR_BayerRG2GRAY, COLOR_BayerRG2BGR, false}, true;
  if (e == "bayer_gbrg8") return l = {CV_8UC1, COLOR_BayerGR2GRAY, COLOR_BayerGR2BGR, false}, true;
  if (e == "bayer_grbg8") return l = {CV_8UC1, COLOR_BayerGB2GRAY, COLOR_BayerGB2BGR, false}, true;
  if (e == "yuv422" || e == "UYVY") return l = {CV_8UC2, COLOR_YUV2GRAY_UYVY, COLOR_YUV2BGR_UYVY, false}, true;
  if (e == "yuv422_yuy2" || e == "YUYV") return l = {CV_8UC2, COLOR_YUV2GRAY_YUY2, COLOR_YUV2BGR_YUY2, false}, true;
  return false;
}

// Why the image's declared layout cannot be its data ("" when it can).
std::string layout_refusal(const ImageView& in, const Layout& l) {
  const auto refused = [&in](const std::string& rule) {
    return "image " + std::to_string(in.width) + "x" + std::to_string(in.height) + " step " + std::to_string(in.step) +
           " with " + std::to_string(in.size) + " bytes of " + std::string(in.encoding) + ": " + rule;
  };
  if (in.width == 0 || in.height == 0) return refused("no pixels");
  if (in.width > kMaxImageSide || in.height > kMaxImageSide)
    return refused("larger than " + std::to_string(kMaxImageSide) + " px a side");
  const auto row = static_cast<std::size_t>(in.width) * CV_ELEM_SIZE(l.type);
  const auto declared = static_cast<std::size_t>(in.step) * in.height;
  if (in.step < row) return refused("step shorter than a row (" + std::to_string(row) + " bytes)");
  if (in.step % CV_ELEM_SIZE1(l.type) != 0) return refused("step not a whole number of channels");
  if (declared > kMaxImageBytes) return refused("more than " + std::to_string(kMaxImageBytes >> 20) + " MiB");
  if (in.size != declared) return refused("step x height is " + std::to_string(declared) + " bytes");
  if (CV_MAT_CN(l.type) == 2 && in.width % 2 != 0) return refused("odd width (yuv422 pairs pixels)");
  return {};
}

void convert(const ImageView& in, const Layout& l, const std::string& want, cv::Mat& out) {
  cv::Mat src(static_cast<int>(in.height), static_cast<int>(in.width), l.type, const_cast<std::uint8_t*>(in.data),
              in.step);
  cv::Mat swapped;
  if (in.big_endian && CV_MAT_DEPTH(l.type) == CV_16U) {
    src.copyTo(swapped);
    for (int r = 0; r < swapped.rows; ++r) {
      auto* p = swapped.ptr<std::uint16_t>(r);
      for (int c = 0; c < swapped.cols; ++c) p[c] = static_cast<std::uint16_t>((p[c] >> 8) | (p[c] << 8));
    }
    src = swapped;
  }
  const bool grey = want == "mono8" || (want == "auto" && l.grey_like);
  if (CV_MAT_DEPTH(l.type) == CV_16U) {  // 16 bits: the high byte, then as an 8-bit grey image
    cv::Mat eight(src.rows, src.cols, CV_8UC1);
    for (int r = 0; r < src.rows; ++r) {
      const auto* in = src.ptr<std::uint16_t>(r);
      auto* o = eight.ptr<std::uint8_t>(r);
      for (int c = 0; c < src.cols; ++c) o[c] = static_cast<std::uint8_t>(in[c] >> 8);
    }
    if (grey)
      eight.copyTo(out);
    else
      cv::cvtColor(eight, out, cv::COLOR_GRAY2BGR);
    return;
  }
  const int code = grey ? l.to_grey : l.to_bgr;
  if (code < 0)
    src.copyTo(out);  // same size every time: reuses out's buffer
  else
    cv::cvtColor(src, out, code);
}

}  // namespace

bool decode_image(const ImageView& in, const std::string& want, cv::Mat& out, std::string& why) {
  Layout l{};
  if (!layout_of(in.encoding, l)) {
    why = "unsupported encoding '" + std::string(in.encoding) + "'";
    return false;
  }
  if (why = layout_refusal(in, l); !why.empty()) return false;
  try {
    convert(in, l, want, out);
  } catch (const std::exception& e) {  // OpenCV's own checks: never an exception out of a receive thread
    why = "image " + std::to_string(in.width) + "x" + std::to_string(in.height) + " of " + std::string(in.encoding) +
          " could not be converted: " + e.what();
    return false;
  }
  return true;
}

const char* encoding_of(const cv::Mat& image) {
  if (image.type() == CV_8UC1) return "mono8";
  if (image.type() == CV_8UC3) return "bgr8";
  return "";
}

}  // namespace softservo::ros_common
