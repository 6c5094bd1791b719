#include "synthetic_images.hpp"

#include "png_writer.hpp"

#include <unistd.h>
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
