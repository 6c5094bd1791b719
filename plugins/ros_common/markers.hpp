// The run as rviz markers (visualization_msgs/MarkerArray), in the camera's
// frame: the tracked points (green; lost ones red), the targets of the η
// coordinates that are image points (red), the error from each to its
// target (a yellow line), and the time, error norm and state as text. Plain
// data: each family turns a Marker into its own message.
//
// A pixel (u, v) is put on its viewing ray at `marker_depth` in the camera's
// optical frame (REP 103: x right, y down, z forward):
//   (x, y, z) = ((u − cx)·d/f, (v − cy)·d/f, d),
// so, seen through an rviz Camera display of that frame (with the camera's
// own f, cx, cy), each marker sits on its pixel.
#pragma once

#include <softservo/settings.hpp>

#include <string>
#include <vector>

namespace softservo::ros_common {

struct TelemetrySample;

struct MarkerSettings {
  bool enabled = true;
  std::string frame_id;
  Ints image_points;  // η indices i: (η_i, η_{i+1}) is a pixel
  double depth = 1.0, focal_length = 800.0;
  Doubles principal_point;
  static const SettingsSpec<MarkerSettings>& spec();
};

struct Marker {
  enum Type { SphereList = 7, LineList = 5, Text = 9 };  // visualization_msgs/Marker's type constants
  enum Action { Add = 0, Delete = 2 };
  const char* ns = "";
  int id = 0;
  int type = SphereList;
  int action = Add;
  double scale = 0.0;  // m: sphere diameter, line width, text height
  float rgba[4] = {0, 0, 0, 1};
  std::vector<double> xyz;  // points (x, y, z triples); for Text its position
  std::string text;
};

// The markers of one sample into `out` (resized to the same count every
// time; the publisher thread's buffers are reused).
void build_markers(const MarkerSettings& s, const TelemetrySample& sample, std::vector<Marker>& out);

}  // namespace softservo::ros_common
