#include "axis_mapping.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace softservo::ros_common {

namespace {
constexpr const char* kCartesian[6] = {"x", "y", "z", "rx", "ry", "rz"};
}

AxisRef parse_axis(const std::string& text) {
  AxisRef a;
  a.name = text;
  if (!a.name.empty() && a.name[0] == '-') {
    a.sign = -1.0;
    a.name.erase(0, 1);
  }
  if (a.name.empty()) throw std::invalid_argument("empty axis name '" + text + "'");
  for (int i = 0; i < 6; ++i)
    if (a.name == kCartesian[i]) a.cartesian = i;
  return a;
}

std::vector<AxisRef> parse_axes(const std::vector<std::string>& texts, bool cartesian) {
  std::vector<AxisRef> out;
  for (const auto& t : texts) {
    out.push_back(parse_axis(t));
    if (cartesian && out.back().cartesian < 0)
      throw std::invalid_argument("'" + t + "' is not a Cartesian axis (x, y, z, rx, ry, rz, each optionally '-')");
  }
  return out;
}

void quaternion_to_rpy(double qx, double qy, double qz, double qw, double rpy[3]) {
  rpy[0] = std::atan2(2 * (qw * qx + qy * qz), 1 - 2 * (qx * qx + qy * qy));
  rpy[1] = std::asin(std::clamp(2 * (qw * qy - qz * qx), -1.0, 1.0));
  rpy[2] = std::atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz));
}

}  // namespace softservo::ros_common
