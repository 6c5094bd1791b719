#include "markers.hpp"

#include "telemetry_core.hpp"

#include <softservo/error.hpp>

#include <cmath>
#include <cstdio>

namespace softservo::ros_common {

const SettingsSpec<MarkerSettings>& MarkerSettings::spec() {
  using S = MarkerSettings;
  static const auto spec = [] {
    SettingsSpec<S> s;
    s.field("markers", &S::enabled)
        .def(true)
        .doc("publish NS/markers (visualization_msgs/MarkerArray): points, targets, error and state for rviz");
    s.field("frame_id", &S::frame_id)
        .def("camera")
        .doc("the camera's optical frame the markers are in (the image header's frame_id)");
    s.field("image_points", &S::image_points)
        .def(Ints{})
        .range(0, 1000)
        .doc(
            "η indices i whose pair (η_i, η_{i+1}) is an image point (a `point` feature's block): its target and "
            "error are drawn");
    s.field("marker_depth", &S::depth)
        .def(1.0)
        .above(0.0)
        .unit("m")
        .doc("distance along the optical axis at which pixels are drawn");
    s.field("focal_length", &S::focal_length)
        .def(800.0)
        .above(0.0)
        .unit("px")
        .doc("the camera's focal length, to put a pixel on its viewing ray");
    s.field("principal_point", &S::principal_point)
        .def(Doubles{319.5, 239.5})
        .size(2)
        .doc("the camera's principal point [cx, cy], px");
    return s;
  }();
  return spec;
}

namespace {

void put(const MarkerSettings& s, double u, double v, std::vector<double>& xyz) {
  const double k = s.depth / s.focal_length;
  xyz.push_back((u - s.principal_point[0]) * k);
  xyz.push_back((v - s.principal_point[1]) * k);
  xyz.push_back(s.depth);
}

Marker& begin(std::vector<Marker>& out, std::size_t i, const char* ns, int type, double scale,
              std::initializer_list<float> rgba) {
  Marker& m = out[i];
  m.ns = ns, m.id = static_cast<int>(i), m.type = type, m.scale = scale;
  std::copy(rgba.begin(), rgba.end(), m.rgba);
  m.xyz.clear();
  m.text.clear();
  return m;
}

}  // namespace

void build_markers(const MarkerSettings& s, const TelemetrySample& sample, std::vector<Marker>& out) {
  if (s.principal_point.size() != 2) return;
  out.resize(5);
  const double px = s.depth / s.focal_length;  // one pixel, in m
  Marker& points = begin(out, 0, "points", Marker::SphereList, 8 * px, {0.1f, 0.9f, 0.1f, 1.0f});
  Marker& lost = begin(out, 1, "lost", Marker::SphereList, 8 * px, {0.9f, 0.1f, 0.1f, 1.0f});
  for (int j = 0; j < sample.points.size(); ++j) {
    const double u = sample.points.uv(2 * j), v = sample.points.uv(2 * j + 1);
    if (!std::isfinite(u) || !std::isfinite(v)) continue;
    put(s, u, v, sample.points.valid[static_cast<std::size_t>(j)] ? points.xyz : lost.xyz);
  }
  Marker& targets = begin(out, 2, "targets", Marker::SphereList, 8 * px, {0.9f, 0.1f, 0.1f, 0.6f});
  Marker& error = begin(out, 3, "error", Marker::LineList, 2 * px, {1.0f, 0.85f, 0.1f, 1.0f});
  for (const auto i64 : s.image_points) {
    const auto i = static_cast<Eigen::Index>(i64);
    if (i + 1 >= sample.eta.size()) continue;
    put(s, sample.target(i), sample.target(i + 1), targets.xyz);
    put(s, sample.eta(i), sample.eta(i + 1), error.xyz);
    put(s, sample.target(i), sample.target(i + 1), error.xyz);
  }
  Marker& text = begin(out, 4, "state", Marker::Text, 16 * px, {1.0f, 1.0f, 1.0f, 1.0f});
  put(s, s.principal_point[0], s.principal_point[1] - 200.0, text.xyz);  // above the image's centre
  char line[128];
  std::snprintf(line, sizeof line, "t = %.2f s  |err| = %.2f  ", sample.t, sample.error.norm());
  text.text = line + sample.state;
  // rviz refuses a list marker without points: an empty one is deleted instead.
  for (auto& m : out) m.action = m.type != Marker::Text && m.xyz.empty() ? Marker::Delete : Marker::Add;
}

}  // namespace softservo::ros_common
