// Draws what the controller sees over a frame: tracked points (valid ones as
// green rings with their index, invalid ones as red crosses), the target of
// every `point` feature (red +), the line from each point to its target, and
// the time and the error as text, each coordinate at its unit's precision.
// The image observers get it as ObserverView::overlay (observer_set.hpp).
#pragma once

#include "config/pipeline_config.hpp"
#include "run/pipeline.hpp"

#include <opencv2/core/mat.hpp>

#include <string>
#include <vector>

namespace softservo::host {

// Drawing pieces the overlay and the --pick window share.
// The frame as BGR into `out` (grey frames converted).
void frame_to_bgr(const cv::Mat& frame, cv::Mat& out);
// One line of white text outlined in black at the top left, readable on any image.
void put_caption(cv::Mat& img, const std::string& text, double scale);
// True when a window can be opened (DISPLAY or WAYLAND_DISPLAY is set and not empty).
bool has_graphical_session();

class Overlay {
 public:
  Overlay(const PipelineConfig& cfg, const Pipeline& p);
  // Writes a BGR image into `out`: `frame` (or, without one, a blank
  // canvas) with the points s, the targets, loop time t and the error.
  // OpenCV's drawing allocates as it draws: the host draws only for an
  // observer that asked for the overlay.
  void draw(const Frame* frame, const PointSet& s, VectorCRef error, double t, cv::Mat& out) const;

 private:
  struct PointTarget {
    int point;
    double u, v;
  };
  std::vector<PointTarget> targets_;
  std::vector<std::string> units_;  // of each η coordinate
  cv::Size canvas_{640, 480};
};

}  // namespace softservo::host
