// softservo/pick_window.hpp — a window a person clicks points in, before
// the run: `softservo run --pick` shows the first camera frame in it and
// reads the clicks and keys that place the tracker's initial points.
//
// An optional second interface, found by dynamic_cast on a loaded component
// (as FaultTarget and Identifiable are). In-tree, the `media.display`
// observer implements it, so the host reaches the window code (OpenCV
// HighGUI and its toolkit) through the plugin mechanism and links none of it:
//
//   class Display final : public softservo::Observer, public softservo::PickWindow { ... };
//
// What the events mean (the host's picking rules, observe/point_picker.hpp):
//   Click   place the next point at `at` (image pixel)
//   Undo    remove the last point (right click, Backspace)
//   Accept  start the run, once every point is placed (Enter, Space)
//   Cancel  do not start the run (Esc, q, the window closed)
//
// Since API minor 8.
#pragma once

#include <opencv2/core/mat.hpp>

namespace softservo {

// What a person did in the window.
struct PickEvent {
  enum class Kind { None, Click, Undo, Accept, Cancel };
  Kind kind = Kind::None;
  cv::Point2d at;  // image pixel, for Click
};

class PickWindow {
 public:
  virtual ~PickWindow();

  // Shows `image` (BGR, 8-bit), opening the window on the first call. May
  // block briefly and throw Error (no graphical session, ...).
  virtual void show(const cv::Mat& image) = 0;
  // Waits at most about 20 ms for the next action; Kind::None when there
  // was none. A window the person closed reports Cancel.
  virtual PickEvent next_event() = 0;
};

}  // namespace softservo
