// Conformance must fail this law on `velocity-limit` only: u = −λ Â⁻¹ Δη,
// correct in every way except that it declares `max_velocity` and ignores it.
#include <softservo/linalg.hpp>
#include <softservo/plugin.hpp>

namespace {

using namespace softservo;

struct UnlimitedSettings {
  Doubles max_velocity;
  static const SettingsSpec<UnlimitedSettings>& spec() {
    static const auto spec = [] {
      SettingsSpec<UnlimitedSettings> s;
      s.field("max_velocity", &UnlimitedSettings::max_velocity)
          .def(Doubles{0.0})
          .scalar_ok()
          .at_least(0.0)
          .unit("m/s")
          .doc("velocity limit (ignored: the bug)");
      return s;
    }();
    return spec;
  }
};

class UnlimitedController final : public Controller {
 public:
  explicit UnlimitedController(const Context& ctx) : n_(std::max(ctx.robot_coordinates(), 1)), solver_(1) {
    (void)ctx.params.as<UnlimitedSettings>();  // read, then ignored: the bug
  }
  void reset(int m) override {
    solver_.resize(m, n_);
    y_ = Vector::Zero(m);
  }
  void update(const ControlInput& in, ControlOutput& out) override {
    y_ = -1.0 * in.error;
    out.near_singular = solver_.solve(in.jacobian, y_, out.u);
    out.p.setZero();
    out.energy = 0.5 * in.error.squaredNorm();
  }

 private:
  int n_;
  RobustSolver solver_;
  Vector y_;
};

}  // namespace

SOFTSERVO_PLUGIN(unlimited_controller_plugin,
                 softservo::describe<UnlimitedController>("broken_unlimited", "1.0.0",
                                                          "IBVS law that ignores its velocity limit",
                                                          UnlimitedSettings::spec()))
