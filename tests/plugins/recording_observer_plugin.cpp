// Observers for the host's tests (tests/unit/test_observer.cpp):
//   test.recorder          writes every view it is handed to `path`, one
//                          line per hook, so a test can compare what the
//                          observer saw with log.csv;
//   test.throwing_observer throws from the hook named by `hook` (at cycle
//                          `at` for on_cycle), to prove the host disables it
//                          and the run goes on.
#include <softservo/plugin.hpp>
#include <softservo/settings.hpp>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace {

using namespace softservo;

struct RecorderSettings {
  std::string path;
  bool frame = false, overlay = false;
  static const SettingsSpec<RecorderSettings>& spec() {
    static const auto spec = [] {
      SettingsSpec<RecorderSettings> s;
      s.field("path", &RecorderSettings::path).required().doc("file the views are written to");
      s.field("frame", &RecorderSettings::frame).def(false).doc("ask for the camera frame");
      s.field("overlay", &RecorderSettings::overlay).def(false).doc("ask for the overlay image");
      return s;
    }();
    return spec;
  }
};

// Lines: "start,t,state", "cycle,n,t,state,eta..,err..,target..,u..,x..,A(row-major)..,p..,H,s(u v valid)..,
// frame_index,overlay_cols", "finish,t,reason". Numbers with %.17g: exact.
class Recorder final : public Observer {
 public:
  explicit Recorder(const Context& ctx) : settings_(ctx.params.as<RecorderSettings>()) {}
  ~Recorder() override {
    if (file_) std::fclose(file_);
  }
  static std::vector<ParamSpec> params() { return RecorderSettings::spec().params(); }
  bool wants_frame() const override { return settings_.frame; }
  bool wants_overlay() const override { return settings_.overlay; }

  void on_start(const ObserverView& v) override {
    file_ = std::fopen(settings_.path.c_str(), "w");
    if (!file_) throw Error("cannot write " + settings_.path);
    std::fprintf(file_, "start,%.17g,%s,%ld\n", v.t, to_string(v.state), v.cycle);
  }
  void on_cycle(const ObserverView& v) override {
    std::fprintf(file_, "cycle,%ld,%.17g,%s", v.cycle, v.t, to_string(v.state));
    for (VectorCRef vec : {v.eta, v.error, v.target, v.u, v.x})
      for (Eigen::Index i = 0; i < vec.size(); ++i) std::fprintf(file_, ",%.17g", vec(i));
    for (Eigen::Index i = 0; i < v.jacobian.rows(); ++i)
      for (Eigen::Index j = 0; j < v.jacobian.cols(); ++j) std::fprintf(file_, ",%.17g", v.jacobian(i, j));
    for (Eigen::Index i = 0; i < v.p.size(); ++i) std::fprintf(file_, ",%.17g", v.p(i));
    std::fprintf(file_, ",%.17g", v.energy);
    for (int k = 0; k < v.points.size(); ++k)
      std::fprintf(file_, ",%.17g,%.17g,%d", v.points.uv(2 * k), v.points.uv(2 * k + 1), int(v.points.valid[k]));
    std::fprintf(file_, ",%lld,%d\n", v.frame ? static_cast<long long>(v.frame->index) : -2LL,
                 v.overlay ? v.overlay->cols : -1);
  }
  void on_finish(const ObserverView& v) override {
    std::fprintf(file_, "finish,%.17g,%s,%s\n", v.t, to_string(v.state), v.stop_reason);
    std::fclose(file_);
    file_ = nullptr;
  }

 private:
  RecorderSettings settings_;
  std::FILE* file_ = nullptr;
};

struct ThrowingSettings {
  std::string hook;
  int at = 10;
  static const SettingsSpec<ThrowingSettings>& spec() {
    static const auto spec = [] {
      SettingsSpec<ThrowingSettings> s;
      s.field("hook", &ThrowingSettings::hook)
          .def("on_cycle")
          .one_of({"on_start", "on_cycle", "on_finish"})
          .doc("the hook that throws");
      s.field("at", &ThrowingSettings::at).def(10).at_least(0).doc("on_cycle: the cycle it throws at");
      return s;
    }();
    return spec;
  }
};

class ThrowingObserver final : public Observer {
 public:
  explicit ThrowingObserver(const Context& ctx) : settings_(ctx.params.as<ThrowingSettings>()) {}
  static std::vector<ParamSpec> params() { return ThrowingSettings::spec().params(); }
  void on_start(const ObserverView&) override {
    if (settings_.hook == "on_start") throw std::runtime_error("telemetry link down");
  }
  void on_cycle(const ObserverView& v) override {
    ++cycles_seen_;
    if (settings_.hook == "on_cycle" && v.cycle == settings_.at)
      throw std::runtime_error("telemetry link down at cycle " + std::to_string(v.cycle));
    if (cycles_seen_ > settings_.at + 1 && settings_.hook == "on_cycle")
      std::abort();  // called again after it threw: the host did not disable it
  }
  void on_finish(const ObserverView&) override {
    if (settings_.hook == "on_finish") throw std::runtime_error("cannot flush");
    if (settings_.hook == "on_cycle") std::abort();  // disabled observers get no on_finish
  }

 private:
  ThrowingSettings settings_;
  long cycles_seen_ = 0;
};

}  // namespace

SOFTSERVO_PLUGIN(recording_observer_plugin,
                 softservo::describe<Recorder>("test.recorder", "1.0.0", "writes every observer view to a file",
                                               Recorder::params()),
                 softservo::describe<ThrowingObserver>("test.throwing_observer", "1.0.0",
                                                       "throws from one hook, to test the host's containment",
                                                       ThrowingObserver::params()))
