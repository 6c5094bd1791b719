#include "controllers/ibvs_controller.hpp"

#include "controllers/law_params.hpp"
#include "controllers/static_law.hpp"

#include <algorithm>

namespace softservo::controllers {

namespace {

struct IbvsSettings {
  double gain;
  LawLimits limits;
  static const SettingsSpec<IbvsSettings>& spec() {
    using S = IbvsSettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.field("gain", &S::gain)
          .def(1.0)
          .above(0.0)
          .unit("1/s")
          .doc("λ of u = −λ Â⁻¹ Δη: the exponential decay rate of Δη with an exact Â (keep λ·δt << 1)");
      s.include(&S::limits, LawLimits::spec());
      return s;
    }();
    return spec;
  }
};

}  // namespace

std::vector<ParamSpec> IbvsController::params() { return IbvsSettings::spec().params(); }

IbvsController::IbvsController(const Context& ctx) {
  const auto s = ctx.params.as<IbvsSettings>();
  const int m = ctx.task_dim, n = ctx.robot_coordinates();
  gain_ = s.gain;
  limit_ = VelocityLimit(s.limits.max_velocity.expand(std::max(n, 0), "max_velocity"));
  if (m <= 0) throw ConfigError("gain", "ibvs needs the task dimension m > 0");
  if (n <= 0 || n > m) throw ConfigError("gain", "ibvs needs 0 < n ≤ m robot coordinates");
  solver_ = RobustSolver(m, n, s.limits.max_condition);
  effort_ = Vector::Zero(m);
}

void IbvsController::reset(int m) {
  if (m != effort_.size())
    throw Error("ibvs configured for m = " + std::to_string(effort_.size()) + ", reset with m = " + std::to_string(m));
  effort_.setZero();
}

void IbvsController::update(const ControlInput& in, ControlOutput& out) {
  static_law_update(gain_, in.jacobian, in, out, solver_, effort_, limit_);
}

}  // namespace softservo::controllers
