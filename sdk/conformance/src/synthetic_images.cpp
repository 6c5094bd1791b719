#include "synthetic_images.hpp"

#include "png_writer.hpp"

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace softservo::conformance::detail {

TexturedScene::TexturedScene(int width, int height, std::vector<cv::Point2d> dots, double dot_sigma)
    : w_(width), h_(height), dots_(std::move(dots)), sigma_(dot_sigma) {}

cv::Point2d TexturedScene::dot(std::size_t i, cv::Point2d t, double angle) const {
  const cv::Point2d c(0.5 * (w_ - 1), 0.5 * (h_ - 1));
  const cv::Point2d d = dots_[i] - c;
  const double ca = std::cos(angle), sa = std::sin(angle);
  return cv::Point2d(ca * d.x - sa * d.y, sa * d.x + ca * d.y) + c + t;
}

void TexturedScene::render(cv::Point2d t, double angle, cv::Mat& out) const {
  out.create(h_, w_, CV_8UC3);
  const cv::Point2d c(0.5 * (w_ - 1), 0.5 * (h_ - 1));
  const double ca = std::cos(angle), sa = std::sin(angle);
  const double inv2s2 = 1.0 / (2.0 * sigma_ * sigma_);
  for (int v = 0; v < h_; ++v) {
    auto* row = out.ptr<cv::Vec3b>(v);
    for (int u = 0; u < w_; ++u) {
      // Back to plane coordinates: p = Rᵀ(q − c − t) + c.
      const double qx = u - c.x - t.x, qy = v - c.y - t.y;
      const double px = ca * qx + sa * qy + c.x, py = -sa * qx + ca * qy + c.y;
      // Background: two oblique waves — textured everywhere, never below 120.
      double g = 175.0 + 22.0 * std::sin(0.19 * px + 0.11 * py) + 18.0 * std::sin(0.07 * px - 0.23 * py + 1.3);
      for (const auto& d : dots_) {
        const double r2 = (px - d.x) * (px - d.x) + (py - d.y) * (py - d.y);
        if (r2 < 50.0 * sigma_ * sigma_) g -= 170.0 * std::exp(-r2 * inv2s2);
      }
      const auto b = static_cast<unsigned char>(std::clamp(std::lround(g), 0L, 255L));
      row[u] = cv::Vec3b(b, b, b);
    }
  }
}

SilhouetteScene::SilhouetteScene(int width, int height, double radius) : w_(width), h_(height), R_(radius) {
  const int n = 4000;
  curve_.reserve(n);
  const cv::Point2d c(0.5 * (w_ - 1), 0.5 * (h_ - 1));
  for (int i = 0; i < n; ++i) {
    const double phi = 2.0 * M_PI * i / n;
    const double r = radius_at(phi);
    curve_.emplace_back(c.x + r * std::cos(phi), c.y - r * std::sin(phi));  // v down: counter-clockwise on screen
  }
}

double SilhouetteScene::radius_at(double phi) const {
  return R_ * (1.0 + 0.12 * std::cos(3.0 * phi) + 0.08 * std::sin(2.0 * phi));
}

void SilhouetteScene::render(cv::Point2d t, double angle, cv::Mat& out) const {
  out.create(h_, w_, CV_8UC3);
  const cv::Point2d c(0.5 * (w_ - 1), 0.5 * (h_ - 1));
  const double ca = std::cos(angle), sa = std::sin(angle);
  constexpr int kSub = 8;
  for (int v = 0; v < h_; ++v) {
    auto* row = out.ptr<cv::Vec3b>(v);
    for (int u = 0; u < w_; ++u) {
      // Farther than 2 px (radially) from the curve, the pixel is wholly in
      // or out: only pixels on the outline are sampled.
      {
        const double qx = u - c.x - t.x, qy = v - c.y - t.y;
        const double px = ca * qx + sa * qy, py = -sa * qx + ca * qy;
        const double gap = std::hypot(px, py) - radius_at(std::atan2(-py, px));
        if (std::abs(gap) > 2.0) {
          const auto g = static_cast<unsigned char>(gap < 0 ? 210 : 30);
          row[u] = cv::Vec3b(g, g, g);
          continue;
        }
      }
      int in = 0;
      for (int j = 0; j < kSub; ++j)
        for (int i = 0; i < kSub; ++i) {
          // A sample of the pixel's area, back to the shape's frame.
          const double qx = u - 0.5 + (i + 0.5) / kSub - c.x - t.x, qy = v - 0.5 + (j + 0.5) / kSub - c.y - t.y;
          const double px = ca * qx + sa * qy, py = -sa * qx + ca * qy;
          in += std::hypot(px, py) < radius_at(std::atan2(-py, px)) ? 1 : 0;
        }
      const double cover = static_cast<double>(in) / (kSub * kSub);
      const auto g = static_cast<unsigned char>(std::lround(30.0 + 180.0 * cover));
      row[u] = cv::Vec3b(g, g, g);
    }
  }
}

double SilhouetteScene::distance(cv::Point2d p, cv::Point2d t, double angle, bool* inside) const {
  const cv::Point2d c(0.5 * (w_ - 1), 0.5 * (h_ - 1));
  const double ca = std::cos(angle), sa = std::sin(angle);
  // p in the shape's frame, then the nearest point of the polyline.
  const double qx = p.x - c.x - t.x, qy = p.y - c.y - t.y;
  const cv::Point2d q(ca * qx + sa * qy + c.x, -sa * qx + ca * qy + c.y);
  double best = 1e300;
  cv::Point2d nearest;
  for (std::size_t i = 0; i < curve_.size(); ++i) {
    const cv::Point2d a = curve_[i], b = curve_[(i + 1) % curve_.size()], ab = b - a;
    const double f = std::clamp((q - a).dot(ab) / ab.dot(ab), 0.0, 1.0);
    const cv::Point2d m = a + f * ab;
    const double d = std::hypot(m.x - q.x, m.y - q.y);
    if (d < best) {
      best = d;
      nearest = m;
    }
  }
  if (inside) {
    const cv::Point2d d = nearest - c;
    const cv::Point2d img(ca * d.x - sa * d.y + c.x + t.x, sa * d.x + ca * d.y + c.y + t.y);
    *inside = img.x >= 0.5 && img.y >= 0.5 && img.x <= w_ - 1.5 && img.y <= h_ - 1.5;
  }
  return best;
}

const std::vector<cv::Point2d>& tracker_dots() {
  static const std::vector<cv::Point2d> dots{{80.3, 70.6},  {160.8, 69.2},  {240.1, 71.4},
                                             {79.5, 170.2}, {161.4, 168.7}, {239.6, 170.9}};
  return dots;
}

namespace {

struct FrameFolder {
  std::string path;
  FrameFolder() {
    std::error_code ec;
    const auto dir = std::filesystem::temp_directory_path(ec) / ("softservo-conformance-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir, ec);
    TexturedScene scene(160, 120, {{40, 40}, {120, 40}, {80, 90}});
    cv::Mat img;
    for (int i = 0; i < 6; ++i) {
      scene.render({0.5 * i, 0.25 * i}, 0.0, img);
      write_png((dir / ("frame_" + std::to_string(1000 + i) + ".png")).string(), img);
    }
    path = dir.string();
  }
  ~FrameFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

}  // namespace

const std::string& synthetic_frame_folder() {
  static FrameFolder folder;
  return folder.path;
}

}  // namespace softservo::conformance::detail
