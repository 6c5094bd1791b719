#include "observe/point_picker.hpp"

#include "observe/overlay.hpp"

#include "softservo/error.hpp"

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

namespace softservo::host {

void PointPicker::click(const cv::Point2d& at, const cv::Size& image) {
  if (complete()) return;
  if (at.x < 0 || at.y < 0 || at.x > image.width - 1 || at.y > image.height - 1) return;
  points_.push_back(at);
}

void PointPicker::undo() {
  if (!points_.empty()) points_.pop_back();
}

std::string PointPicker::instruction() const {
  if (complete()) return fmt::format("{} points: Enter to start, Backspace to undo, Esc to cancel", k_);
  return fmt::format("click point {} of {} (right click / Backspace: undo, Esc: cancel)", points_.size(), k_);
}

void PointPicker::draw(const cv::Mat& frame, cv::Mat& out) const {
  frame_to_bgr(frame, out);
  const cv::Scalar green(40, 180, 40);
  for (std::size_t i = 0; i < points_.size(); ++i) {
    cv::drawMarker(out, points_[i], green, cv::MARKER_CROSS, 14, 1, cv::LINE_AA);
    cv::circle(out, points_[i], 7, green, 1, cv::LINE_AA);
    cv::putText(out, std::to_string(i), points_[i] + cv::Point2d(9, -9), cv::FONT_HERSHEY_SIMPLEX, 0.5, green, 1,
                cv::LINE_AA);
  }
  put_caption(out, instruction(), 0.5);
}

std::optional<std::vector<cv::Point2d>> pick_points(const cv::Mat& frame, int k, PickWindow& window) {
  if (k < 1) throw Error("--pick: the pipeline needs no points to pick");
  PointPicker picker(k);
  cv::Mat canvas;
  bool dirty = true;
  for (;;) {
    if (dirty) {
      picker.draw(frame, canvas);
      window.show(canvas);
      dirty = false;
    }
    const PickEvent e = window.next_event();
    switch (e.kind) {
      case PickEvent::Kind::None:
        break;
      case PickEvent::Kind::Click:
        picker.click(e.at, frame.size()), dirty = true;
        break;
      case PickEvent::Kind::Undo:
        picker.undo(), dirty = true;
        break;
      case PickEvent::Kind::Accept:
        if (picker.complete()) return picker.points();
        break;
      case PickEvent::Kind::Cancel:
        return std::nullopt;
    }
  }
}

std::string initial_points_override(const std::vector<cv::Point2d>& points) {
  std::string rows;
  for (const auto& p : points) rows += fmt::format("{}[{:.2f}, {:.2f}]", rows.empty() ? "" : ", ", p.x, p.y);
  return "tracker.initial_points=[" + rows + "]";
}

}  // namespace softservo::host
