#include "observe/overlay.hpp"

#include "util/unit_format.hpp"

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <cstdlib>

namespace softservo::host {

void frame_to_bgr(const cv::Mat& frame, cv::Mat& out) {
  if (frame.channels() == 1)
    cv::cvtColor(frame, out, cv::COLOR_GRAY2BGR);
  else
    frame.copyTo(out);
}

void put_caption(cv::Mat& img, const std::string& text, double scale) {
  // The black outline without anti-aliasing: under the anti-aliased white
  // text it looks the same, and a 3 px anti-aliased stroke cost 1.6 ms of
  // the 1.9 ms an overlay took (370 us this way), in the control thread.
  cv::putText(img, text, {10, 22}, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3, cv::LINE_8);
  cv::putText(img, text, {10, 22}, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

bool has_graphical_session() {
  const auto set = [](const char* name) {
    const char* value = std::getenv(name);
    return value && *value;  // DISPLAY= (empty) is no display
  };
  return set("DISPLAY") || set("WAYLAND_DISPLAY");
}

Overlay::Overlay(const PipelineConfig& cfg, const Pipeline& p) {
  for (const auto& f : cfg.features)
    if (f.plugin == "point" && f.points.size() == 1 && f.target.size() == 2)
      targets_.push_back({f.points[0], f.target[0], f.target[1]});
  for (const auto& f : p.features)
    for (int j = 0; j < f.dim; ++j) units_.push_back(f.feature->unit());
}

void Overlay::draw(const Frame* frame, const PointSet& s, VectorCRef error, double t, cv::Mat& out) const {
  if (frame && !frame->image.empty()) {
    frame_to_bgr(frame->image, out);
  } else {
    out.create(canvas_, CV_8UC3);
    out.setTo(cv::Scalar(255, 255, 255));
  }
  const cv::Scalar green(40, 180, 40), red(30, 30, 220), blue(200, 90, 20);
  for (const auto& target : targets_) {
    const cv::Point2d goal(target.u, target.v);
    cv::drawMarker(out, goal, red, cv::MARKER_CROSS, 16, 2);
    if (target.point < s.size() && s.valid[static_cast<std::size_t>(target.point)])
      cv::line(out, cv::Point2d(s.uv(2 * target.point), s.uv(2 * target.point + 1)), goal, blue, 1, cv::LINE_AA);
  }
  for (int j = 0; j < s.size(); ++j) {
    const cv::Point2d p(s.uv(2 * j), s.uv(2 * j + 1));
    if (s.valid[static_cast<std::size_t>(j)]) {
      cv::circle(out, p, 6, green, 2, cv::LINE_AA);
      cv::putText(out, std::to_string(j), p + cv::Point2d(8, -8), cv::FONT_HERSHEY_SIMPLEX, 0.45, green, 1,
                  cv::LINE_AA);
    } else {
      cv::drawMarker(out, p, red, cv::MARKER_TILTED_CROSS, 12, 2);
    }
  }
  // Each coordinate at its unit's precision (an angle error of 0.003 rad is not "0.00").
  const std::vector<double> err(error.data(), error.data() + error.size());
  const std::string text = fmt::format("t = {:.2f} s   error = {}", t, format_grouped(err, units_, 6));
  put_caption(out, text, 0.55);
}

}  // namespace softservo::host
