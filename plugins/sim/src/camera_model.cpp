// Pinhole camera: look-at pose with roll, OpenCV distortion model.
#include "sim/camera_model.hpp"

#include <cmath>
#include <stdexcept>

namespace softservo::sim {

PinholeCamera::PinholeCamera(const CameraConfig& c) : c_(c) {
  if (c.width < 1 || c.height < 1 || !(c.fx > 0) || !(c.fy > 0))
    throw std::invalid_argument("camera: width, height, fx and fy must be positive");
  Eigen::Vector3d z = c.look_at - c.position;
  if (z.norm() < 1e-12) throw std::invalid_argument("camera: look_at equals position");
  z.normalize();
  Eigen::Vector3d up_perp = c.up - c.up.dot(z) * z;
  if (up_perp.norm() < 1e-9 * c.up.norm() || c.up.norm() == 0)
    throw std::invalid_argument("camera: 'up' is parallel to the viewing direction");
  const Eigen::Vector3d y = -up_perp.normalized();
  const Eigen::Vector3d x = y.cross(z);
  const double r = c.roll_deg * M_PI / 180.0;
  const Eigen::Vector3d xr = std::cos(r) * x + std::sin(r) * y;
  const Eigen::Vector3d yr = -std::sin(r) * x + std::cos(r) * y;
  R_.row(0) = xr.transpose();
  R_.row(1) = yr.transpose();
  R_.row(2) = z.transpose();
  t_ = -R_ * c.position;
}

bool PinholeCamera::has_distortion() const {
  for (double d : c_.distortion)
    if (d != 0.0) return true;
  return false;
}

Eigen::Vector2d PinholeCamera::distort_to_pixel(double x, double y) const {
  const auto& d = c_.distortion;
  const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
  const double radial = 1.0 + d[0] * r2 + d[1] * r4 + d[4] * r6;
  const double xd = x * radial + 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x);
  const double yd = y * radial + d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y;
  return {c_.fx * xd + c_.cx, c_.fy * yd + c_.cy};
}

bool PinholeCamera::project(const Eigen::Vector3d& Xw, Eigen::Vector2d& uv) const {
  const Eigen::Vector3d Xc = to_camera(Xw);
  if (!(Xc.z() > 1e-9)) return false;
  uv = distort_to_pixel(Xc.x() / Xc.z(), Xc.y() / Xc.z());
  return true;
}

bool PinholeCamera::project_ideal(const Eigen::Vector3d& Xw, Eigen::Vector2d& uv) const {
  const Eigen::Vector3d Xc = to_camera(Xw);
  if (!(Xc.z() > 1e-9)) return false;
  uv = {c_.fx * Xc.x() / Xc.z() + c_.cx, c_.fy * Xc.y() / Xc.z() + c_.cy};
  return true;
}

}  // namespace softservo::sim
