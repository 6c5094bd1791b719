#include "observe/point_picker.hpp"

#include "observe/overlay.hpp"

#include "softservo/error.hpp"

#include <fmt/format.h>
#include <opencv2/highgui.hpp>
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
      case PickEvent::Kind::None: break;
      case PickEvent::Kind::Click: picker.click(e.at, frame.size()), dirty = true; break;
      case PickEvent::Kind::Undo: picker.undo(), dirty = true; break;
      case PickEvent::Kind::Accept:
        if (picker.complete()) return picker.points();
        break;
      case PickEvent::Kind::Cancel: return std::nullopt;
    }
  }
}

std::string initial_points_override(const std::vector<cv::Point2d>& points) {
  std::string rows;
  for (const auto& p : points) rows += fmt::format("{}[{:.2f}, {:.2f}]", rows.empty() ? "" : ", ", p.x, p.y);
  return "tracker.initial_points=[" + rows + "]";
}

namespace {
extern "C" void on_pick_mouse(int event, int x, int y, int, void* user) {
  auto* pending = static_cast<std::vector<PickEvent>*>(user);
  if (event == cv::EVENT_LBUTTONDOWN) pending->push_back({PickEvent::Kind::Click, cv::Point2d(x, y)});
  if (event == cv::EVENT_RBUTTONDOWN) pending->push_back({PickEvent::Kind::Undo, {}});
}
}  // namespace

HighGuiPickWindow::HighGuiPickWindow(std::string title) : title_(std::move(title)) {
  if (!has_graphical_session())
    throw Error("--pick needs a graphical session (DISPLAY is not set); give the tracker `initial = [[u, v], ...]` "
                "or let it find the markers in the first frame");
  // GUI_NORMAL: no toolbar, and no context menu stealing the right click (Qt).
  cv::namedWindow(title_, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);
  cv::setMouseCallback(title_, on_pick_mouse, &pending_);
}

HighGuiPickWindow::~HighGuiPickWindow() {
  cv::setMouseCallback(title_, nullptr, nullptr);
  cv::destroyWindow(title_);
  cv::waitKey(1);  // lets the GUI thread actually close it
}

void HighGuiPickWindow::show(const cv::Mat& image) { cv::imshow(title_, image); }

PickEvent HighGuiPickWindow::next_event() {
  const int key = cv::waitKey(20);
  switch (key & 0xff) {
    case 13: case 10: case ' ': pending_.push_back({PickEvent::Kind::Accept, {}}); break;
    case 8: case 127: pending_.push_back({PickEvent::Kind::Undo, {}}); break;
    case 27: case 'q': pending_.push_back({PickEvent::Kind::Cancel, {}}); break;
    default: break;
  }
  if (pending_.empty() && cv::getWindowProperty(title_, cv::WND_PROP_VISIBLE) < 1) return {PickEvent::Kind::Cancel, {}};
  if (pending_.empty()) return {};
  const PickEvent e = pending_.front();
  pending_.erase(pending_.begin());
  return e;
}

}  // namespace softservo::host
