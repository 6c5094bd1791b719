// Conformance must fail this law on `velocity-limit` only: u = −λ Â⁻¹ Δη
// scaled down by L / max|u_i| when it is over its limit L, without the final
// clamp — the product rounds one ulp above L in a few percent of cases,
// which a limit and a peak that are powers of two can never show.
#include <softservo/linalg.hpp>
#include <softservo/plugin.hpp>
#include <softservo/settings.hpp>

namespace {

using namespace softservo;

struct UnclampedSettings {
  double max_velocity = 0.0;
  static const SettingsSpec<UnclampedSettings>& spec() {
    static const auto spec = [] {
      SettingsSpec<UnclampedSettings> s;
      s.field("max_velocity", &UnclampedSettings::max_velocity)
          .def(0.0)
          .at_least(0.0)
          .unit("m/s")
          .doc("velocity limit per coordinate (0: none)");
      return s;
    }();
    return spec;
  }
};

class UnclampedController final : public Controller {
 public:
  explicit UnclampedController(const Context& ctx)
      : n_(std::max(ctx.robot_coordinates(), 1)), solver_(1), limit_(ctx.params.as<UnclampedSettings>().max_velocity) {}
  void reset(int m) override {
    solver_.resize(m, n_);
    y_ = Vector::Zero(m);
  }
  void update(const ControlInput& in, ControlOutput& out) override {
    y_ = -1.0 * in.error;
    out.near_singular = solver_.solve(in.jacobian, y_, out.u);
    const double peak = out.u.cwiseAbs().maxCoeff();
    if (limit_ > 0 && peak > limit_) out.u *= limit_ / peak;  // the bug: no clamp of the product
    out.p.setZero();
    out.energy = 0.5 * in.error.squaredNorm();
  }

 private:
  int n_;
  RobustSolver solver_;
  double limit_;
  Vector y_;
};

}  // namespace

SOFTSERVO_PLUGIN(unclamped_controller_plugin,
                 softservo::describe<UnclampedController>("broken_unclamped", "1.0.0",
                                                          "IBVS law whose rescaled u can round over its limit",
                                                          UnclampedSettings::spec().params()))
