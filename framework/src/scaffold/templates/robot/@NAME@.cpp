// @NAME@ — a robot driver: x (dof() coordinates) and velocity commands.
// As written: a simulated robot whose x integrates the accepted command.
// Replace start/read/command/stop with calls to your hardware; keep the
// refusals (non-finite, too fast, or leaving the workspace: fault, robot
// held at rest) and declare what the hardware allows: max_velocity() and
// workspace() are the limits the host's guard enforces when a pipeline
// sets none of its own.
#include <softservo/plugin.hpp>     // describe, SOFTSERVO_PLUGIN, the kind interfaces, ParamSpec, ConfigError
#include <softservo/settings.hpp>   // SettingsSpec, PerCoordinate: parameters declared once
#include <softservo/workspace.hpp>  // Workspace: the box x stays in

namespace {

using namespace softservo;

// The parameters, declared once: each name is bound to the member it is
// read into, and the member's type fixes the parameter's type.
struct Settings {
  int dof = 2;
  double max_velocity = 0.1;
  Doubles workspace_min{-1.0}, workspace_max{1.0};

  static const SettingsSpec<Settings>& spec() {
    static const auto spec = [] {
      SettingsSpec<Settings> s;
      s.field("dof", &Settings::dof).def(2).range(1, 6).doc("number of task coordinates");
      s.field("max_velocity", &Settings::max_velocity).def(0.1).above(0.0).unit("m/s")
          .doc("largest |u_i| accepted; faster commands are refused");
      s.field("workspace_min", &Settings::workspace_min).def(Doubles{-1.0}).scalar_ok().unit("m")
          .doc("lower corner of the box x stays in, one per coordinate (or one for all)");
      s.field("workspace_max", &Settings::workspace_max).def(Doubles{1.0}).scalar_ok().unit("m")
          .doc("upper corner of the box x stays in, one per coordinate (or one for all)");
      return s;
    }();
    return spec;
  }
};

class @CLASS@ final : public Robot, public Workspace {
 public:
  explicit @CLASS@(const Context& ctx) : @CLASS@(ctx.params.as<Settings>()) {}
  explicit @CLASS@(const Settings& s)
      : x_(Vector::Zero(s.dof)),
        max_velocity_(s.max_velocity),
        // One value per coordinate, or one for all of them (PerCoordinate expands and checks the count).
        lo_(PerCoordinate{s.workspace_min}.expand(s.dof, "workspace_min")),
        hi_(PerCoordinate{s.workspace_max}.expand(s.dof, "workspace_max")) {
    // The box must hold the start (x = 0 here; your robot's read() on real hardware).
    for (Eigen::Index i = 0; i < x_.size(); ++i)
      if (!(lo_(i) <= x_(i) && x_(i) <= hi_(i)))
        throw ConfigError("workspace_min", "the workspace must hold the start, x = 0");
  }
  static std::vector<ParamSpec> params() { return Settings::spec().params(); }

  int dof() const override { return static_cast<int>(x_.size()); }
  void start() override {}
  void read(VectorRef x) override { x = x_; }
  Status command(VectorCRef u, double dt) override {
    if (u.size() != x_.size()) return Status::fault("command of the wrong size");
    if (!u.allFinite()) return Status::fault("non-finite command refused");  // x not touched: held at rest
    if (u.cwiseAbs().maxCoeff() > max_velocity_) return Status::fault("command above max_velocity refused");
    for (Eigen::Index i = 0; i < u.size(); ++i) {
      const double next = x_(i) + u(i) * dt;
      if (next < lo_(i) || next > hi_(i)) return Status::fault("command leaving the workspace refused");
    }
    x_ += u * dt;
    return Status::ok();
  }
  Status stop() override { return Status::ok(); }  // nothing moves between commands here
  double max_velocity() const override { return max_velocity_; }
  void workspace(VectorRef lo, VectorRef hi) const noexcept override {
    lo = lo_;
    hi = hi_;
  }

 private:
  Vector x_;
  double max_velocity_;
  Vector lo_, hi_;  // the workspace
};

}  // namespace

SOFTSERVO_PLUGIN(@NAME@, softservo::describe<@CLASS@>("@NAME@", "0.1.0", "simulated robot (skeleton)",
                                                     @CLASS@::params()))
