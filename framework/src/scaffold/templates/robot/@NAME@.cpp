// @NAME@ — a robot driver: x (dof() coordinates) and velocity commands.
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
