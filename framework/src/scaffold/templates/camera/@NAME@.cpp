// @NAME@ — a camera: frames with capture times.
// As written: a synthetic moving pattern at `fps`. Replace start() and
// grab() with your device; throw Error from start() when it is absent.
#include <softservo/plugin.hpp>    // describe, SOFTSERVO_PLUGIN, the kind interfaces, ParamSpec, ConfigError
#include <softservo/settings.hpp>  // SettingsSpec, PerCoordinate: parameters declared once

#include <cmath>  // std::isfinite, std::sqrt, ...

namespace {

using namespace softservo;

// The parameters, declared once: each name is bound to the member it is
// read into, and the member's type fixes the parameter's type.
struct Settings {
  int width = 320;
  int height = 240;
  double fps = 30.0;

  static const SettingsSpec<Settings>& spec() {
    static const auto spec = [] {
      SettingsSpec<Settings> s;
      s.field("width", &Settings::width).def(320).range(16, 8192).unit("px").doc("frame width");
      s.field("height", &Settings::height).def(240).range(16, 8192).unit("px").doc("frame height");
      s.field("fps", &Settings::fps).def(30.0).above(0.0).unit("Hz").doc("frame rate");
      return s;
    }();
    return spec;
  }
};

class @CLASS@ final : public Camera {
 public:
  explicit @CLASS@(const Context& ctx) : @CLASS@(ctx.params.as<Settings>()) {}
  explicit @CLASS@(const Settings& s) : w_(s.width), h_(s.height), fps_(s.fps) {}
  static std::vector<ParamSpec> params() { return Settings::spec().params(); }

  void start() override { image_.create(h_, w_, CV_8UC1); }

  // [loop] A new frame every 1/fps s; in between, the last one again.
  bool grab(double t, Frame& out) override {
    const auto index = static_cast<std::int64_t>(std::floor(t * fps_ + 1e-9));
    if (index != out.index) {
      for (int v = 0; v < h_; ++v)
        for (int u = 0; u < w_; ++u)
          image_.at<unsigned char>(v, u) = static_cast<unsigned char>((u + v + 4 * index) & 0xff);
      image_.copyTo(out.image);
      out.index = index;
      out.t = index / fps_;
    }
    return true;
  }
  int width() const override { return w_; }
  int height() const override { return h_; }

 private:
  int w_, h_;
  double fps_;
  cv::Mat image_;
};

}  // namespace

SOFTSERVO_PLUGIN(@NAME@, softservo::describe<@CLASS@>("@NAME@", "0.1.0", "synthetic pattern camera (skeleton)",
                                                     @CLASS@::params()))
