// ros.velocity's axis mapping: no ROS needed.
#include "axis_mapping.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

using namespace softservo::ros_common;

TEST_CASE("axis names: sign prefix, Cartesian index, joint names") {
  const AxisRef a = parse_axis("-rz");
  CHECK(a.name == "rz");
  CHECK(a.sign == -1.0);
  CHECK(a.cartesian == 5);
  const AxisRef j = parse_axis("elbow_joint");
  CHECK(j.sign == 1.0);
  CHECK(j.cartesian == -1);
  CHECK_THROWS_AS(parse_axis("-"), std::invalid_argument);
  CHECK_THROWS_AS(parse_axes({"x", "elbow"}, true), std::invalid_argument);
  CHECK(parse_axes({"x", "elbow"}, false).size() == 2);
}

TEST_CASE("quaternion to roll, pitch, yaw") {
  double rpy[3];
  const double h = std::sqrt(0.5);
  quaternion_to_rpy(0, 0, h, h, rpy);  // 90° about z
  CHECK(rpy[0] == doctest::Approx(0.0));
  CHECK(rpy[1] == doctest::Approx(0.0));
  CHECK(rpy[2] == doctest::Approx(M_PI / 2));
  quaternion_to_rpy(h, 0, 0, h, rpy);  // 90° about x
  CHECK(rpy[0] == doctest::Approx(M_PI / 2));
}
