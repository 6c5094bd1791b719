// Conformance must fail this law on `velocity-limit` only: u = −λ Â⁻¹ Δη,
// correct in every way except that it declares `max_velocity` and ignores it.
#include <softservo/linalg.hpp>
#include <softservo/plugin.hpp>

namespace {

using namespace softservo;

class UnlimitedController final : public Controller {
 public:
  explicit UnlimitedController(const Context& ctx) : n_(std::max(ctx.robot_coordinates(), 1)), solver_(1) {
    (void)ctx.params.get_doubles("max_velocity");  // read, then ignored: the bug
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
                                                          {softservo::ParamSpec::numbers("max_velocity")
                                                               .def(softservo::Doubles{0.0})
                                                               .scalar_ok()
                                                               .at_least(0.0)
                                                               .unit("x unit/s")
                                                               .doc("velocity limit (ignored: the bug)")}))
