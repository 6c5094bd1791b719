// @NAME@ — an observer: sees every cycle of the run, read-only (telemetry,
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
