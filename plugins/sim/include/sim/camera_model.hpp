// sim/camera_model.hpp — a pinhole camera with OpenCV's distortion model.
//
// Pose: the camera sits at `position` and looks at `look_at`; image "up" is
// the projection of the world vector `up`; `roll_deg` then turns the camera
// about its optical axis (positive: the image content turns clockwise... it
// is the camera frame that turns counter-clockwise about +z_c). Frames follow
// OpenCV: x_c right, y_c down, z_c forward. World → camera: X_c = R X + t.
//
// Projection (identical to cv::projectPoints): x = X_c/Z_c, y = Y_c/Z_c,
// r² = x² + y², radial 1 + k1 r² + k2 r⁴ + k3 r⁶, tangential p1, p2,
// u = fx x'' + cx, v = fy y'' + cy. Pixel (i, j) has its centre at u = i, v = j.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>

namespace softservo::sim {

struct CameraConfig {
  int width = 640, height = 480;
  double fx = 800.0, fy = 800.0, cx = 319.5, cy = 239.5;
  std::array<double, 5> distortion{0, 0, 0, 0, 0};  // k1, k2, p1, p2, k3
  Eigen::Vector3d position{0.45, -0.20, 0.55};
  Eigen::Vector3d look_at{0.45, 0.0, 0.215};
  Eigen::Vector3d up{0.0, 0.0, 1.0};
  double roll_deg = 0.0;
  double noise_px = 0.0;         // σ of Gaussian noise on image positions, px
  double intensity_noise = 1.0;  // σ of Gaussian sensor noise, grey levels
  double fps = 30.0;
};

class PinholeCamera {
 public:
  // Throws std::invalid_argument for a degenerate pose (look_at = position,
  // up parallel to the viewing direction) or non-positive intrinsics.
  explicit PinholeCamera(const CameraConfig& c);

  const CameraConfig& config() const { return c_; }
  const Eigen::Matrix3d& R() const { return R_; }  // world -> camera
  const Eigen::Vector3d& t() const { return t_; }
  bool has_distortion() const;

  Eigen::Vector3d to_camera(const Eigen::Vector3d& Xw) const { return R_ * Xw + t_; }
  // Pixel of a world point. Returns false (uv unspecified) if the point is
  // not in front of the camera.
  bool project(const Eigen::Vector3d& Xw, Eigen::Vector2d& uv) const;
  // Same without distortion (the ideal pinhole the renderer rasterises in).
  bool project_ideal(const Eigen::Vector3d& Xw, Eigen::Vector2d& uv) const;
  // Applies the distortion to a normalised point (x, y) and maps to pixels.
  Eigen::Vector2d distort_to_pixel(double x, double y) const;
  bool inside_image(const Eigen::Vector2d& uv) const {
    return uv.x() >= -0.5 && uv.y() >= -0.5 && uv.x() <= c_.width - 0.5 && uv.y() <= c_.height - 0.5;
  }

 private:
  CameraConfig c_;
  Eigen::Matrix3d R_;
  Eigen::Vector3d t_;
};

}  // namespace softservo::sim
