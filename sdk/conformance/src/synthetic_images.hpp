// Synthetic images with exact ground truth, for the tracker and camera checks.
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace softservo::conformance::detail {

// A textured plane with dark round dots (markers) on a smooth, gradient-rich
// background, seen after a rigid motion: image point q = R(angle)(p − c) + c + t
// for a plane point p, c the image centre. Rendered analytically (no
// resampling), so the dots' true centres are known to machine precision.
class TexturedScene {
 public:
  TexturedScene(int width, int height, std::vector<cv::Point2d> dots, double dot_sigma = 2.2);
  // BGR image of the plane moved by translation t (px) and rotation angle (rad).
  void render(cv::Point2d t, double angle, cv::Mat& out) const;
  // Where dot i appears in that image.
  cv::Point2d dot(std::size_t i, cv::Point2d t, double angle) const;
  const std::vector<cv::Point2d>& dots() const { return dots_; }
  int width() const { return w_; }
  int height() const { return h_; }

 private:
  int w_, h_;
  std::vector<cv::Point2d> dots_;
  double sigma_;
};

// A bright closed shape on a dark plain backdrop, for trackers of outlines
// (trait "outline"): the curve r(φ) = R (1 + 0.12 cos 3φ + 0.08 sin 2φ)
// about the image centre, moved rigidly like TexturedScene's plane. Each
// pixel is the shape's coverage of its area (8 × 8 samples), as a camera
// integrates it, so the outline's true position is known to ~0.02 px.
class SilhouetteScene {
 public:
  SilhouetteScene(int width, int height, double radius = 55.0);
  void render(cv::Point2d t, double angle, cv::Mat& out) const;  // BGR
  // Distance from p to the true outline of that image, and whether the
  // outline's point nearest to p lies inside the image (0.5 px or more from
  // its edge).
  double distance(cv::Point2d p, cv::Point2d t, double angle, bool* inside = nullptr) const;
  int width() const { return w_; }
  int height() const { return h_; }

 private:
  double radius_at(double phi) const;
  int w_, h_;
  double R_;
  std::vector<cv::Point2d> curve_;  // the outline at rest, 4000 points counter-clockwise on screen
};

// The dots of the scene the tracker checks render (320 × 240 image), in
// plane coordinates; also the `initial` points a tracker is given.
const std::vector<cv::Point2d>& tracker_dots();

// A folder (created once per process, removed at exit) holding a short
// sequence of numbered PNG frames, for cameras whose source is a path.
const std::string& synthetic_frame_folder();

}  // namespace softservo::conformance::detail
