#include "controllers/law_params.hpp"

namespace softservo::controllers {

const SettingsSpec<LawLimits>& LawLimits::spec() {
  using S = LawLimits;
  static const auto spec = [] {
    SettingsSpec<S> s;
    s.field("max_velocity", &S::max_velocity)
        .def(Doubles{0.0})
        .at_least(0.0)
        .per_robot_coordinate()
        .unit("x unit/s")
        .doc(
            "velocity limit, one value or one per robot coordinate: when any |u_i| exceeds its limit, u is "
            "scaled down uniformly (direction kept); 0 = no limit of the law's own");
    s.field("max_condition", &S::max_condition)
        .def(1e4)
        .at_least(1.0)
        .doc(
            "singular values of Â below σ_max/max_condition are damped (Tikhonov) instead of "
            "inverted, and the cycle is logged as near-singular");
    return s;
  }();
  return spec;
}

}  // namespace softservo::controllers
