// @NAME@ — a velocity control law u(Δη, Â).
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
      // u is a velocity of the robots' coordinates x: declare the unit your
      // robots use (m/s for a Cartesian hand like the robot skeleton's,
      // rad/s for joints), so `inspect` and the reports say what it means.
      s.field("max_velocity", &Settings::max_velocity).def(0.0).at_least(0.0).unit("m/s")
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
      : gain_(s.gain), max_velocity_(s.max_velocity), n_(std::max(ctx.robot_coordinates(), 1)) {}
  static std::vector<ParamSpec> params() { return Settings::spec().params(); }

  // m feature values; the n robot coordinates came with the Context. With
  // m > n the solver gives the least-squares u = Â⁺ y.
  void reset(int m) override {
    solver_.resize(m, n_);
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
  int n_;
  RobustSolver solver_;
  Vector y_;
};

}  // namespace

SOFTSERVO_PLUGIN(@NAME@, softservo::describe<@CLASS@>("@NAME@", "0.1.0", "u = −λ Â⁻¹ Δη (skeleton)",
                                                     @CLASS@::params()))
