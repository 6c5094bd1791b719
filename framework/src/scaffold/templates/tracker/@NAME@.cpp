// @NAME@ — a tracker: k image points with a validity flag each.
// As written: each point follows the darkness-weighted centroid of the dark
// pixels in a window around its last position (dark dots on a lighter
// surface). A point whose window leaves the image, or that finds no dark
// pixel, is marked invalid — never clamped or guessed.
#include <softservo/plugin.hpp>    // describe, SOFTSERVO_PLUGIN, the kind interfaces, ParamSpec, ConfigError
#include <softservo/settings.hpp>  // SettingsSpec, PerCoordinate: parameters declared once

#include <cmath>  // std::isfinite, std::sqrt, ...

namespace {

using namespace softservo;

// The parameters, declared once: each name is bound to the member it is
// read into, and the member's type fixes the parameter's type.
struct Settings {
  Rows initial_points;
  int radius = 8;
  int threshold = 100;

  static const SettingsSpec<Settings>& spec() {
    static const auto spec = [] {
      SettingsSpec<Settings> s;
      s.field("initial_points", &Settings::initial_points).required().unit("px").doc("starting points [[u, v], ...]");
      s.field("radius", &Settings::radius).def(8).range(2, 100).unit("px").doc("search window half-size");
      s.field("threshold", &Settings::threshold).def(100).range(0, 255).unit("grey level")
          .doc("pixels darker than this belong to a dot");
      return s;
    }();
    return spec;
  }
};

class @CLASS@ final : public Tracker {
 public:
  explicit @CLASS@(const Context& ctx) : @CLASS@(ctx.params.as<Settings>()) {}
  explicit @CLASS@(const Settings& s) : initial_(s.initial_points), radius_(s.radius), threshold_(s.threshold) {
    for (const auto& row : initial_)
      if (row.size() != 2) throw ConfigError("initial_points", "each initial point is [u, v]");
  }
  static std::vector<ParamSpec> params() { return Settings::spec().params(); }

  int point_count() const override { return static_cast<int>(initial_.size()); }

  void init(const Frame* first, const TrackContext& ctx, PointSet& s) override {
    s.resize(point_count());
    for (int i = 0; i < s.size(); ++i) {
      s.uv(2 * i) = initial_[i][0];
      s.uv(2 * i + 1) = initial_[i][1];
    }
    if (first) track(first, ctx, s);
  }

  // [loop]
  void track(const Frame* frame, const TrackContext&, PointSet& s) override {
    if (!frame || frame->image.empty()) return;
    const cv::Mat& img = frame->image;
    const int ch = img.channels();
    for (int i = 0; i < s.size(); ++i) {
      if (!s.valid[i]) continue;  // lost points stay lost
      const int cu = static_cast<int>(std::lround(s.uv(2 * i))), cv_ = static_cast<int>(std::lround(s.uv(2 * i + 1)));
      double w = 0, su = 0, sv = 0;
      for (int v = cv_ - radius_; v <= cv_ + radius_; ++v)
        for (int u = cu - radius_; u <= cu + radius_; ++u) {
          if (u < 0 || v < 0 || u >= img.cols || v >= img.rows) continue;
          const int g = img.ptr<unsigned char>(v)[u * ch];  // first channel: grey, or blue of BGR
          if (g < threshold_) {
            w += threshold_ - g;
            su += (threshold_ - g) * u;
            sv += (threshold_ - g) * v;
          }
        }
      const double u = su / w, v = sv / w;
      const bool inside = w > 0 && u >= 2 && v >= 2 && u <= img.cols - 3 && v <= img.rows - 3;
      s.valid[i] = inside ? 1 : 0;
      if (inside) {
        s.uv(2 * i) = u;
        s.uv(2 * i + 1) = v;
      }
    }
  }

 private:
  Rows initial_;
  int radius_, threshold_;
};

}  // namespace

SOFTSERVO_PLUGIN(@NAME@, softservo::describe<@CLASS@>("@NAME@", "0.1.0", "dark-dot centroid tracker (skeleton)",
                                                     @CLASS@::params()))
