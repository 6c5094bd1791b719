#include "segmentation.hpp"

#include "softservo/error.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>

namespace softservo::trackers {

SegmentationOptions::Channel SegmentationOptions::parse_channel(const std::string& name) {
  if (name == "grey") return Channel::Grey;
  if (name == "red") return Channel::Red;
  if (name == "green") return Channel::Green;
  if (name == "blue") return Channel::Blue;
  if (name == "yellow_blue") return Channel::YellowBlue;
  if (name == "red_green") return Channel::RedGreen;
  throw ConfigError("channel", "unknown channel '" + name + "' (grey, red, green, blue, yellow_blue, red_green)");
}

void Segmentation::extract(const cv::Mat& frame, cv::Mat& out) const {
  using Channel = SegmentationOptions::Channel;
  out.create(frame.rows, frame.cols, CV_8U);
  if (frame.channels() == 1) {
    frame.copyTo(out);
    return;
  }
  if (opt_.channel == Channel::Grey) {
    cv::cvtColor(frame, out, cv::COLOR_BGR2GRAY);
    return;
  }
  for (int r = 0; r < frame.rows; ++r) {
    const cv::Vec3b* in = frame.ptr<cv::Vec3b>(r);
    std::uint8_t* o = out.ptr<std::uint8_t>(r);
    for (int c = 0; c < frame.cols; ++c) {
      const int b = in[c][0], g = in[c][1], red = in[c][2];
      int v = 0;
      switch (opt_.channel) {
        case Channel::Red:
          v = red;
          break;
        case Channel::Green:
          v = g;
          break;
        case Channel::Blue:
          v = b;
          break;
        case Channel::YellowBlue:
          v = 128 + (red + g) / 2 - b;
          break;
        case Channel::RedGreen:
          v = 128 + (red - g) / 2;
          break;
        case Channel::Grey:
          break;
      }
      o[c] = static_cast<std::uint8_t>(std::clamp(v, 0, 255));
    }
  }
}

void Segmentation::init(const cv::Mat& first) {
  if (first.channels() == 1 && opt_.channel != SegmentationOptions::Channel::Grey)
    throw Error("channel needs a colour camera, the first frame is grey (use channel = \"grey\")");
  const auto kernel = [](int px) { return px > 1 ? cv::Mat::ones(px, px, CV_8U) : cv::Mat(); };
  open_kernel_ = kernel(opt_.open_px);
  close_kernel_ = kernel(opt_.close_px);
  channel_.create(first.rows, first.cols, CV_8U);
  raw_.create(first.rows, first.cols, CV_8U);
  mask_.create(first.rows, first.cols, CV_8U);
  extract(first, channel_);
  threshold_ = opt_.threshold;
  if (opt_.otsu)
    threshold_ = static_cast<int>(cv::threshold(channel_, raw_, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU));
  segment(first);
  backdrop_ = opt_.backdrop_level;
  if (backdrop_ < 0) {
    // The median of the pixels that are not the object.
    std::array<long, 256> hist{};
    long total = 0;
    for (int r = 0; r < channel_.rows; ++r) {
      const std::uint8_t* v = channel_.ptr<std::uint8_t>(r);
      const std::uint8_t* m = mask_.ptr<std::uint8_t>(r);
      for (int c = 0; c < channel_.cols; ++c)
        if (!m[c]) {
          ++hist[v[c]];
          ++total;
        }
    }
    long seen = 0;
    backdrop_ = 0;
    for (int i = 0; i < 256; ++i)
      if ((seen += hist[static_cast<std::size_t>(i)]) * 2 >= total) {
        backdrop_ = i;
        break;
      }
  }
}

void Segmentation::segment(const cv::Mat& frame) {
  extract(frame, channel_);
  // Object above the threshold (bright) or at or below it (dark).
  cv::threshold(channel_, raw_, threshold_, 255, opt_.bright ? cv::THRESH_BINARY : cv::THRESH_BINARY_INV);
  if (!close_kernel_.empty())
    cv::morphologyEx(raw_, mask_, cv::MORPH_CLOSE, close_kernel_);
  else
    raw_.copyTo(mask_);
}

void Segmentation::open(cv::Mat& region) const {
  if (!open_kernel_.empty()) cv::morphologyEx(region, region, cv::MORPH_OPEN, open_kernel_);
}

}  // namespace softservo::trackers
