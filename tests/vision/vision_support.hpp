// vision_support.hpp — what the vision tests share: parameter sets filled
// from a component's declarations, synthetic footage of a deforming
// textured sponge with dark marker dots at known positions, and error
// statistics.
#pragma once

#include "softservo/camera.hpp"
#include "softservo/component.hpp"

#include <opencv2/core.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace vision_test {

// The declared defaults, then `overrides` (as the host would resolve them).
softservo::Context context_for(const std::vector<softservo::ParamSpec>& specs,
                               const std::map<std::string, softservo::Value>& overrides = {});

// Random smooth texture (grey 110..210) with the same statistics as the
// sponge's; `seed` fixes it.
cv::Mat random_texture(cv::Size size, std::uint64_t seed);

// Draws a dark dot (grey `level`) of radius r at sub-pixel centre c, with
// 8×8 supersampled coverage, so its true centroid is c.
void draw_dot(cv::Mat& grey, cv::Point2d c, double r, double level = 25.0);

// A textured sponge on a table, deformed smoothly over time (rotation,
// translation and a sinusoidal bend), with 5 dark dots fixed on it.
struct SpongeOptions {
  int width = 640, height = 480;
  int frames = 300;
  double noise_px = 0.2;         // σ of the per-frame jitter of each dot's drawn position, px
  double intensity_noise = 2.0;  // σ of sensor noise, grey levels
  double dot_radius = 4.5;       // px
  double amplitude = 40.0;       // px of translation
  double bend = 6.0;             // px of bending
  // A marker hidden (not drawn) in frames [occlude_from, occlude_from + occlude_frames).
  int occlude_marker = -1, occlude_from = 0, occlude_frames = 0;
  // Extra leftward drift, px per frame, to push markers out of the image.
  double drift = 0.0;
  bool bgr = false;
  std::uint64_t seed = 7;
};

class SyntheticSponge {
 public:
  explicit SyntheticSponge(SpongeOptions o = {});
  // Renders frame n (time n/30 s) into f, and the drawn centre of each marker
  // into truth (with the position noise; noise-free ones into ideal when not
  // null), drawn[i] = 1 when marker i is in the picture (not hidden, centre
  // inside the image).
  void render(int n, softservo::Frame& f, std::vector<cv::Point2d>& truth, std::vector<int>& drawn,
              std::vector<cv::Point2d>* ideal = nullptr);
  int markers() const { return static_cast<int>(object_pts_.size()); }
  const SpongeOptions& options() const { return o_; }

 private:
  cv::Point2d psi(int n, cv::Point2d u) const;      // image -> object coordinates at frame n
  cv::Point2d project(int n, cv::Point2d X) const;  // object -> image (Newton on psi)

  SpongeOptions o_;
  cv::Mat texture_;  // object space, grey
  std::vector<cv::Point2d> object_pts_;
  cv::Mat mapx_, mapy_, img_, noise_;
  cv::RNG rng_;
};

struct ErrorStats {
  std::vector<double> errors;
  double median() const;
  double max() const;
  void add(double e) { errors.push_back(e); }
};

}  // namespace vision_test
