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
// The picking logic (PointPicker, pick_points) is here, in the host; the
// window is a softservo::PickWindow (softservo/pick_window.hpp) that a
// plugin provides (media.display: cli/pick_initial_points.hpp), so tests
// drive the logic with scripted events and no display, and the host links
// no window code.
#pragma once

#include "softservo/pick_window.hpp"

#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

namespace softservo::host {

using softservo::PickEvent;
using softservo::PickWindow;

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

// Runs one picking session on `frame` for k points: the k points in click
// order, or nothing when the user cancelled.
std::optional<std::vector<cv::Point2d>> pick_points(const cv::Mat& frame, int k, PickWindow& window);

// The `--set` override that gives a tracker these initial points:
// "tracker.initial_points=[[u0, v0], [u1, v1], ...]" (pixels, 0.01 px).
std::string initial_points_override(const std::vector<cv::Point2d>& points);

}  // namespace softservo::host
