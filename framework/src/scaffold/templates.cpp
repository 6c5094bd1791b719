#include "scaffold/templates.hpp"

namespace softservo::host::scaffold {

namespace {

const char* kFeature = R"SKEL(// @NAME@ — a deformation feature: one block of η(s) and its analytic ∂η/∂s.
// As written: the centroid of the n selected points (2 values, px). Replace
// eval() with your feature; keep ∂η/∂s exact (conformance compares it with
// finite differences) and flag inputs where it is not defined.
#include <softservo/plugin.hpp>    // describe, SOFTSERVO_PLUGIN, the kind interfaces, ParamSpec, ConfigError
#include <softservo/settings.hpp>  // SettingsSpec, PerCoordinate: parameters declared once

namespace {

using namespace softservo;

// The parameters, declared once: each name is bound to the member it is
// read into, and the member's type fixes the parameter's type.
struct Settings {
  double scale = 1.0;

  static const SettingsSpec<Settings>& spec() {
    static const auto spec = [] {
      SettingsSpec<Settings> s;
      s.field("scale", &Settings::scale).def(1.0).above(0.0).doc("multiplies the centroid (example parameter)");
      return s;
    }();
    return spec;
  }
};

class @CLASS@ final : public Feature {
 public:
  explicit @CLASS@(const Context& ctx) : n_(ctx.feature_points), scale_(ctx.params.as<Settings>().scale) {
    if (n_ < 1) throw ConfigError("points", "@NAME@ needs at least 1 point");
  }
  static std::vector<ParamSpec> params() { return Settings::spec().params(); }

  int dimension() const override { return 2; }
  std::string unit() const override { return "px"; }

  // [loop] No allocation, no throw, never NaN.
  FeatureStatus eval(VectorCRef s, VectorRef eta, MatrixRef jac) const override {
    eta.setZero();
    jac.setZero();
    for (int i = 0; i < n_; ++i) {
      eta(0) += scale_ * s(2 * i) / n_;
      eta(1) += scale_ * s(2 * i + 1) / n_;
      jac(0, 2 * i) = scale_ / n_;
      jac(1, 2 * i + 1) = scale_ / n_;
    }
    return FeatureStatus::Ok;  // the centroid is defined for any points
  }

 private:
  int n_;
  double scale_;
};

}  // namespace

SOFTSERVO_PLUGIN(@NAME@, softservo::describe<@CLASS@>("@NAME@", "0.1.0", "centroid of the selected points (skeleton)",
                                                     @CLASS@::params()))
)SKEL";

const char* kEstimator = R"SKEL(// @NAME@ — a Jacobian estimator: Â ≈ ∂η/∂x, updated every cycle.
// As written: the plain Broyden rule Â ← Â + Γ (δη − Â δx) δxᵀ / (δxᵀ δx),
// skipped when ‖δx‖ is too small to carry information or the input is not
// finite, each correction bounded so noise cannot blow Â up.
#include <softservo/plugin.hpp>    // describe, SOFTSERVO_PLUGIN, the kind interfaces, ParamSpec, ConfigError
#include <softservo/settings.hpp>  // SettingsSpec, PerCoordinate: parameters declared once

#include <algorithm>  // std::min, std::max
#include <cmath>      // std::sqrt, std::isfinite

namespace {

using namespace softservo;

// The parameters, declared once: each name is bound to the member it is
// read into, and the member's type fixes the parameter's type.
struct Settings {
  double gain = 0.05;
  double min_step = 1e-5;

  static const SettingsSpec<Settings>& spec() {
    static const auto spec = [] {
      SettingsSpec<Settings> s;
      s.field("gain", &Settings::gain).def(0.05).range_open_closed(0.0, 1.0).doc("Broyden gain Γ");
      s.field("min_step", &Settings::min_step).def(1e-5).at_least(0.0).unit("x unit")
          .doc("no update while ‖δx‖ is below this: a smaller step is sensor noise, whose quotient δη/δx "
               "would grow Â without bound (set it above your x noise)");
      return s;
    }();
    return spec;
  }
};

class @CLASS@ final : public Estimator {
 public:
  explicit @CLASS@(const Context& ctx) : @CLASS@(ctx, ctx.params.as<Settings>()) {}
  @CLASS@(const Context& ctx, const Settings& s) : m_(ctx.task_dim), gain_(s.gain), min_step_(s.min_step) {
    if (m_ < 1) throw ConfigError("gain", "@NAME@ needs the task dimension m");
    A_ = Matrix::Identity(m_, m_);
    innovation_ = Vector::Zero(m_);  // scratch for update(): [loop] calls must not allocate
  }
  static std::vector<ParamSpec> params() { return Settings::spec().params(); }

  void reset(VectorCRef /*eta0*/, VectorCRef /*x0*/) override { A_ = Matrix::Identity(m_, m_); }

  // [loop] Must leave Â finite whatever the input.
  void update(const EstimatorInput& in) override {
    if (!in.deta.allFinite() || !in.dx.allFinite()) return;
    const double n2 = in.dx.squaredNorm();
    if (!(n2 > min_step_ * min_step_) || !std::isfinite(n2)) return;
    // innovation = δη − Â δx, without a heap temporary (a product inside a
    // larger expression would allocate one).
    innovation_ = in.deta;
    innovation_.noalias() -= A_ * in.dx;
    // Bound the correction to 10 % of ‖Â‖ (and an absolute floor).
    const double scale = innovation_.norm() / std::sqrt(n2);
    if (!std::isfinite(scale)) return;
    const double cap = 0.1 * std::max(A_.norm(), 1.0);
    const double k = gain_ * std::min(1.0, cap / std::max(gain_ * scale, 1e-300));
    innovation_ *= k / n2;
    A_.noalias() += innovation_ * in.dx.transpose();
  }

  const Matrix& jacobian() const override { return A_; }

 private:
  int m_;
  double gain_, min_step_;
  Matrix A_;
  Vector innovation_;
};

}  // namespace

SOFTSERVO_PLUGIN(@NAME@, softservo::describe<@CLASS@>("@NAME@", "0.1.0", "Broyden estimator (skeleton)",
                                                     @CLASS@::params()))
)SKEL";

const char* kController = R"SKEL(// @NAME@ — a velocity control law u(Δη, Â).
// As written: u = −λ Â⁻¹ Δη, inverted robustly (RobustSolver damps
// near-singular Â), scaled down to honour `max_velocity`.
#include <softservo/linalg.hpp>    // RobustSolver, per_coordinate (not included by plugin.hpp)
#include <softservo/plugin.hpp>    // describe, SOFTSERVO_PLUGIN, the kind interfaces, ParamSpec, ConfigError
#include <softservo/settings.hpp>  // SettingsSpec, PerCoordinate: parameters declared once

namespace {

using namespace softservo;

// The parameters, declared once: each name is bound to the member it is
// read into, and the member's type fixes the parameter's type.
struct Settings {
  double gain = 1.0;
  double max_velocity = 0.0;

  static const SettingsSpec<Settings>& spec() {
    static const auto spec = [] {
      SettingsSpec<Settings> s;
      s.field("gain", &Settings::gain).def(1.0).above(0.0).unit("1/s").doc("λ: convergence rate of Δη");
      s.field("max_velocity", &Settings::max_velocity).def(0.0).at_least(0.0).unit("x unit/s")
          .doc("largest |u_i|; u is scaled down uniformly above it (0 = none)");
      return s;
    }();
    return spec;
  }
};

class @CLASS@ final : public Controller {
 public:
  explicit @CLASS@(const Context& ctx) : @CLASS@(ctx, ctx.params.as<Settings>()) {}
  @CLASS@(const Context& ctx, const Settings& s)
      : gain_(s.gain), max_velocity_(s.max_velocity), solver_(std::max(ctx.task_dim, 1)) {}
  static std::vector<ParamSpec> params() { return Settings::spec().params(); }

  void reset(int m) override {
    solver_.resize(m);
    y_ = Vector::Zero(m);
  }

  // [loop] No allocation (buffers sized in reset), no throw, never NaN.
  void update(const ControlInput& in, ControlOutput& out) override {
    y_ = -gain_ * in.error;
    out.near_singular = solver_.solve(in.jacobian, y_, out.u);
    if (!out.u.allFinite()) out.u.setZero();
    const double peak = out.u.cwiseAbs().maxCoeff();
    if (max_velocity_ > 0 && peak > max_velocity_) {
      out.u *= max_velocity_ / peak;
      // The product can round one ulp above the limit, which a robot that
      // checks |u_i| <= max exactly would refuse: clamp it away.
      out.u = out.u.cwiseMax(-max_velocity_).cwiseMin(max_velocity_);
    }
    out.p.setZero();
    out.energy = 0.5 * in.error.squaredNorm();
  }

 private:
  double gain_, max_velocity_;
  RobustSolver solver_;
  Vector y_;
};

}  // namespace

SOFTSERVO_PLUGIN(@NAME@, softservo::describe<@CLASS@>("@NAME@", "0.1.0", "u = −λ Â⁻¹ Δη (skeleton)",
                                                     @CLASS@::params()))
)SKEL";

const char* kRobot = R"SKEL(// @NAME@ — a robot driver: x (dof() coordinates) and velocity commands.
// As written: a simulated robot whose x integrates the accepted command.
// Replace start/read/command/stop with calls to your hardware; keep the
// refusals (non-finite or too fast: fault, robot held at rest).
#include <softservo/plugin.hpp>    // describe, SOFTSERVO_PLUGIN, the kind interfaces, ParamSpec, ConfigError
#include <softservo/settings.hpp>  // SettingsSpec, PerCoordinate: parameters declared once

namespace {

using namespace softservo;

// The parameters, declared once: each name is bound to the member it is
// read into, and the member's type fixes the parameter's type.
struct Settings {
  int dof = 2;
  double max_velocity = 0.1;

  static const SettingsSpec<Settings>& spec() {
    static const auto spec = [] {
      SettingsSpec<Settings> s;
      s.field("dof", &Settings::dof).def(2).range(1, 6).doc("number of task coordinates");
      s.field("max_velocity", &Settings::max_velocity).def(0.1).above(0.0).unit("m/s")
          .doc("largest |u_i| accepted; faster commands are refused");
      return s;
    }();
    return spec;
  }
};

class @CLASS@ final : public Robot {
 public:
  explicit @CLASS@(const Context& ctx) : @CLASS@(ctx.params.as<Settings>()) {}
  explicit @CLASS@(const Settings& s) : x_(Vector::Zero(s.dof)), max_velocity_(s.max_velocity) {}
  static std::vector<ParamSpec> params() { return Settings::spec().params(); }

  int dof() const override { return static_cast<int>(x_.size()); }
  void start() override {}
  void read(VectorRef x) override { x = x_; }
  Status command(VectorCRef u, double dt) override {
    if (u.size() != x_.size()) return Status::fault("command of the wrong size");
    if (!u.allFinite()) return Status::fault("non-finite command refused");  // x not touched: held at rest
    if (u.cwiseAbs().maxCoeff() > max_velocity_) return Status::fault("command above max_velocity refused");
    x_ += u * dt;
    return Status::ok();
  }
  Status stop() override { return Status::ok(); }  // nothing moves between commands here
  double max_velocity() const override { return max_velocity_; }

 private:
  Vector x_;
  double max_velocity_;
};

}  // namespace

SOFTSERVO_PLUGIN(@NAME@, softservo::describe<@CLASS@>("@NAME@", "0.1.0", "simulated robot (skeleton)",
                                                     @CLASS@::params()))
)SKEL";

const char* kCamera = R"SKEL(// @NAME@ — a camera: frames with capture times.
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
)SKEL";

const char* kTracker = R"SKEL(// @NAME@ — a tracker: k image points with a validity flag each.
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
)SKEL";

const char* kObserver = R"SKEL(// @NAME@ — an observer: sees every cycle of the run, read-only (telemetry,
// dashboards, recorders). As written: the time spent in each run state and
// the largest ‖Δη‖ while controlling, printed once at the end of the run.
#include <softservo/plugin.hpp>    // describe, SOFTSERVO_PLUGIN, the kind interfaces, ParamSpec, ConfigError
#include <softservo/settings.hpp>  // SettingsSpec: parameters declared once

#include <algorithm>
#include <cstdio>

namespace {

using namespace softservo;

struct Settings {
  bool quiet = false;

  static const SettingsSpec<Settings>& spec() {
    static const auto spec = [] {
      SettingsSpec<Settings> s;
      s.field("quiet", &Settings::quiet).def(false).doc("print nothing at the end of the run");
      return s;
    }();
    return spec;
  }
};

class @CLASS@ final : public Observer {
 public:
  explicit @CLASS@(const Context& ctx) : quiet_(ctx.params.as<Settings>().quiet), period_(ctx.period) {}
  static std::vector<ParamSpec> params() { return Settings::spec().params(); }

  // Ask for the frame or the overlay only when you use them: either keeps
  // the camera in the control thread.
  bool wants_frame() const override { return false; }

  void on_start(const ObserverView&) override {
    for (double& s : seconds_) s = 0.0;
    peak_error_ = 0.0;
  }

  // [loop] Called from the control thread after the command was sent: quick,
  // no allocation, no blocking (hand slow work to a thread of your own).
  void on_cycle(const ObserverView& v) override {
    seconds_[static_cast<int>(v.state)] += period_;
    if (v.state == RunState::Controlling) peak_error_ = std::max(peak_error_, v.error.norm());
  }

  // After the robots are at rest; may block briefly. An exception from any
  // hook disables this observer with one warning, and the run goes on.
  void on_finish(const ObserverView& v) override {
    if (quiet_) return;
    std::fprintf(stderr, "@NAME@: %s after %.2f s: %.2f s initialising, %.2f s controlling, %.2f s holding; "
                         "largest |error| while controlling %.3g\n",
                 v.stop_reason, v.t, seconds_[0], seconds_[1], seconds_[2], peak_error_);
  }

 private:
  bool quiet_;
  double period_;
  double seconds_[4] = {0, 0, 0, 0};  // per RunState
  double peak_error_ = 0.0;
};

}  // namespace

SOFTSERVO_PLUGIN(@NAME@, softservo::describe<@CLASS@>("@NAME@", "0.1.0", "time per run state (skeleton observer)",
                                                     @CLASS@::params()))
)SKEL";

}  // namespace

std::string component_source(const std::string& kind) {
  if (kind == "feature") return kFeature;
  if (kind == "estimator") return kEstimator;
  if (kind == "controller") return kController;
  if (kind == "robot") return kRobot;
  if (kind == "camera") return kCamera;
  if (kind == "tracker") return kTracker;
  if (kind == "observer") return kObserver;
  return {};
}

std::string cmake_lists() {
  return R"SKEL(# Builds the @NAME@ plugin against an installed softservo:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<softservo prefix> && cmake --build build
#   ctest --test-dir build          # runs `softservo conformance` on it
cmake_minimum_required(VERSION 3.25)
project(@NAME@ VERSION 0.1.0 LANGUAGES CXX)

find_package(softservo 0.1 REQUIRED)

softservo_add_plugin(@NAME@ SOURCES @NAME@.cpp)

enable_testing()
softservo_add_conformance_test(@NAME@)

# Ship: `cmake --install build --prefix P` puts @NAME@.so in P/lib/softservo/plugins;
# point the host at it with --plugin-path or SOFTSERVO_PLUGIN_PATH.
include(GNUInstallDirs)
install(TARGETS @NAME@ LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/softservo/plugins)
)SKEL";
}

std::string readme(const std::string& kind) {
  return "# @NAME@ — a softservo " + kind + R"SKEL( plugin

Written by `softservo new-plugin`. It builds, loads and passes conformance as
it is; edit `@NAME@.cpp` into your own component.

    cmake -S . -B build -DCMAKE_PREFIX_PATH=<softservo prefix>
    cmake --build build
    softservo --plugin-path build plugins        # lists @NAME@
    softservo --plugin-path build inspect @NAME@
    ctest --test-dir build --output-on-failure   # softservo conformance build/@NAME@.so

See the plugin guide (P/share/doc/softservo/plugin-guide.md in the
softservo prefix P, docs/plugin-guide.md in its sources) for the contract of
each kind, which header holds which helper, and what every conformance check
measures; P/share/softservo/examples/polygon_area/ is a complete example.
)SKEL";
}

}  // namespace softservo::host::scaffold
