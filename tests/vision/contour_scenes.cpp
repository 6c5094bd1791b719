#include "contour_scenes.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace contour_test {

using softservo::outline::Point;
using softservo::outline::Points;

std::unique_ptr<softservo::sim::ElasticWorld> make_world(const SceneOptions& o) {
  softservo::sim::WorldConfig w;
  auto& b = w.body;
  b.markers.clear();
  if (o.beam) {
    b.size = {0.30, 0.03, 0.03};
    b.origin = {0.30, -0.015, 0.20};
    b.cells = {10, 1, 1};
    b.element = softservo::sim::ElementType::Tet10;
    b.clamped = softservo::sim::Face::XMinus;
    b.grasps = {softservo::sim::Face::XPlus};
    b.grasp_depth = 0.015;
    w.camera.position = {0.45, -0.55, 0.50};
    w.camera.look_at = {0.45, 0.0, 0.20};
  } else {
    b.clamped.reset();
    b.grasps = {softservo::sim::Face::XMinus, softservo::sim::Face::XPlus};
    if (o.dot) b.markers = {{softservo::sim::Face::ZPlus, 0.5, 0.95}};  // 3 mm from the top face's back edge
  }
  w.camera.roll_deg = o.roll_deg;
  w.camera.noise_px = o.noise_px;
  w.camera.intensity_noise = o.intensity_noise;
  w.render.color = o.color;
  w.render.backdrop = softservo::sim::Backdrop::Plain;
  w.render.grippers = o.grippers;
  w.render.threads = 1;
  auto world = std::make_unique<softservo::sim::ElasticWorld>(w, 3);
  world->start();
  return world;
}

void deform(softservo::sim::ElasticWorld& w, const SceneOptions& o, double a) {
  auto& body = w.body();
  if (o.beam) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translate(Eigen::Vector3d(-0.02 * a, 0, 0.05 * a));
    body.set_grasp_motion(0, T);
  } else {
    // Squeezed by 16 mm, one end lifted 4 mm, both ends turned 8° about y.
    for (int g = 0; g < 2; ++g) {
      const double sign = g == 0 ? 1.0 : -1.0;
      const Eigen::Vector3d c = body.grasp_center(g);
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translate(Eigen::Vector3d(sign * 0.008 * a, 0, (g == 0 ? 0.004 : 0.0) * a));
      T.translate(c);
      T.rotate(Eigen::AngleAxisd(sign * 8.0 * a * M_PI / 180, Eigen::Vector3d::UnitY()));
      T.translate(-c);
      body.set_grasp_motion(g, T);
    }
  }
  if (!body.solve().converged) throw std::runtime_error("contour scene: the deformation did not converge");
}

softservo::Context context(const std::vector<softservo::ParamSpec>& specs,
                           const std::map<std::string, softservo::Value>& overrides, softservo::World* world) {
  softservo::Context c;
  for (const auto& s : specs)
    if (s.default_value()) c.params.set(s.name(), *s.default_value());
  for (const auto& [k, v] : overrides) c.params.set(k, v);
  c.world = world;
  c.instance = "tracker";
  return c;
}

std::map<std::string, softservo::Value> tracker_settings(const SceneOptions& o,
                                                         std::map<std::string, softservo::Value> overrides) {
  std::map<std::string, softservo::Value> s;
  if (o.color) {
    // yellow_blue: the sponge 160..240, the grey grippers 128, the blue cloth ~38.
    s["channel"] = std::string("yellow_blue");
    s["segment"] = std::string("threshold");
    s["threshold"] = std::int64_t{150};
  }
  if (o.beam) s["outline"] = std::string("open");
  for (auto& [k, v] : overrides) s[k] = v;
  return s;
}

Agreement agreement(const softservo::PointSet& s, const softservo::outline::Polyline& truth) {
  Agreement a;
  double sum2 = 0;
  for (int i = 0; i < s.size(); ++i) {
    if (!s.valid[static_cast<std::size_t>(i)]) {
      ++a.invalid;
      continue;
    }
    ++a.valid;
    const double d = truth.distance(Point(s.uv(2 * i), s.uv(2 * i + 1)));
    a.max = std::max(a.max, d);
    sum2 += d * d;
  }
  a.rms = a.valid ? std::sqrt(sum2 / a.valid) : 0.0;
  return a;
}

cv::Mat overlay(const cv::Mat& image, const Points& truth, const softservo::PointSet& s, int zoom) {
  cv::Mat bgr;
  if (image.channels() == 1)
    cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  else
    bgr = image.clone();
  // The window around both outlines, with a margin.
  Point lo(1e9, 1e9), hi(-1e9, -1e9);
  const auto grow = [&](const Point& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const auto& p : truth) grow(p);
  for (int i = 0; i < s.size(); ++i) grow(Point(s.uv(2 * i), s.uv(2 * i + 1)));
  const int m = 25;
  cv::Rect roi(static_cast<int>(lo.x()) - m, static_cast<int>(lo.y()) - m, static_cast<int>(hi.x() - lo.x()) + 2 * m,
               static_cast<int>(hi.y() - lo.y()) + 2 * m);
  roi &= cv::Rect(0, 0, bgr.cols, bgr.rows);
  cv::Mat big;
  cv::resize(bgr(roi), big, cv::Size(), zoom, zoom, cv::INTER_NEAREST);
  // Pixel centre (u, v) maps to ((u - x0 + 0.5) zoom - 0.5, ...); drawn at 1/16 px.
  const auto to = [&](const Point& p) {
    return cv::Point(static_cast<int>(std::lround(((p.x() - roi.x + 0.5) * zoom - 0.5) * 16)),
                     static_cast<int>(std::lround(((p.y() - roi.y + 0.5) * zoom - 0.5) * 16)));
  };
  for (std::size_t i = 0; i < truth.size(); ++i)
    cv::line(big, to(truth[i]), to(truth[(i + 1) % truth.size()]), cv::Scalar(255, 160, 0), 1, cv::LINE_AA, 4);
  for (int i = 0; i < s.size(); ++i) {
    const Point p(s.uv(2 * i), s.uv(2 * i + 1));
    const bool ok = s.valid[static_cast<std::size_t>(i)] != 0;
    cv::circle(big, to(p), 3 * 16, ok ? cv::Scalar(0, 200, 0) : cv::Scalar(0, 0, 255), cv::FILLED, cv::LINE_AA, 4);
    if (i == 0) cv::circle(big, to(p), 7 * 16, cv::Scalar(255, 0, 255), 2, cv::LINE_AA, 4);
  }
  return big;
}

void maybe_write(const std::string& name, const cv::Mat& img) {
  const char* dir = std::getenv("SOFTSERVO_CONTOUR_FIGURES");
  if (!dir || !*dir) return;
  std::filesystem::create_directories(dir);
  cv::imwrite((std::filesystem::path(dir) / (name + ".png")).string(), img, {cv::IMWRITE_PNG_COMPRESSION, 9});
}

}  // namespace contour_test
