// Settings values as the sim components' vectors: lists of a fixed length
// checked and converted (degrees to radians) when a component is built.
#pragma once

#include "sim/kinematics.hpp"

#include <softservo/error.hpp>
#include <softservo/settings.hpp>

#include <cmath>
#include <string>

namespace softservo::sim::detail {

inline constexpr double kDeg = M_PI / 180.0;

inline softservo::Doubles to_doubles(const Vector6d& v, double scale) {
  softservo::Doubles d;
  for (int i = 0; i < 6; ++i) d.push_back(v[i] * scale);
  return d;
}

inline Vector6d vec6(const softservo::Doubles& v, const std::string& key, double scale) {
  if (v.size() != 6) throw softservo::ConfigError(key, key + " must have 6 elements");
  Vector6d out;
  for (int i = 0; i < 6; ++i) out[i] = v[i] * scale;
  return out;
}

inline Eigen::Vector3d vec3(const softservo::Doubles& v, const std::string& key) {
  if (v.size() != 3) throw softservo::ConfigError(key, key + " must have 3 elements");
  return {v[0], v[1], v[2]};
}

}  // namespace softservo::sim::detail
