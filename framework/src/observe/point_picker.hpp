// Click-to-pick initial points (`softservo run --pick`): the first camera
// frame is shown in a window and the user clicks the k points the tracker
// will follow, in index order. The picked points become the tracker's
// `initial` parameter before anything is commanded, so the run (and its
// config.toml) is exactly the one a config with those points would give.
//
// Keys and buttons in the window:
//   left click            the next point (index 0, 1, ... k-1)
//   right click, Backspace remove the last point
//   Enter, Space          accept (only when all k points are placed)
//   Esc, q, closing it    cancel: the run does not start
//
// The picking logic (PointPicker, pick_points) is separate from the window
// (PickWindow), so tests drive it with scripted events and no display.
#pragma once

#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

namespace softservo::host {

// What a user did in the picking window.
struct PickEvent {
  enum class Kind { None, Click, Undo, Accept, Cancel };
  Kind kind = Kind::None;
  cv::Point2d at;  // image pixel, for Click
};

// The state of one picking session: the points so far and how to draw them.
class PointPicker {
 public:
  explicit PointPicker(int k) : k_(k) {}
  const std::vector<cv::Point2d>& points() const { return points_; }
  bool complete() const { return static_cast<int>(points_.size()) == k_; }

  // A click inside the image places the next point (ignored once complete,
  // and outside the image).
  void click(const cv::Point2d& at, const cv::Size& image);
  void undo();

  // The frame with the placed points (numbered) and a line saying what to
  // do next, as BGR into `out`.
  void draw(const cv::Mat& frame, cv::Mat& out) const;
  std::string instruction() const;

 private:
  int k_;
  std::vector<cv::Point2d> points_;
};

// The window the user clicks in. show() displays an image; next_event()
// waits briefly for the next action (Kind::None when there was none).
class PickWindow {
 public:
  virtual ~PickWindow() = default;
  virtual void show(const cv::Mat& image) = 0;
  virtual PickEvent next_event() = 0;
};

// An OpenCV HighGUI window. Throws Error when there is no graphical session.
class HighGuiPickWindow final : public PickWindow {
 public:
  explicit HighGuiPickWindow(std::string title = "softservo: pick the initial points");
  ~HighGuiPickWindow() override;
  void show(const cv::Mat& image) override;
  PickEvent next_event() override;

 private:
  std::string title_;
  std::vector<PickEvent> pending_;  // mouse events, filled by the callback
};

// Runs one picking session on `frame` for k points: the k points in click
// order, or nothing when the user cancelled.
std::optional<std::vector<cv::Point2d>> pick_points(const cv::Mat& frame, int k, PickWindow& window);

// The `--set` override that gives a tracker these initial points:
// "tracker.initial_points=[[u0, v0], [u1, v1], ...]" (pixels, 0.01 px).
std::string initial_points_override(const std::vector<cv::Point2d>& points);

}  // namespace softservo::host
