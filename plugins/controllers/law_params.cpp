#include "controllers/law_params.hpp"

namespace softservo::controllers {

ParamSpec max_velocity_param() {
  return ParamSpec::numbers("max_velocity").def(Doubles{0.0}).scalar_ok().at_least(0.0).unit("x unit/s")
      .doc("velocity limit, one value or one per coordinate: when any |u_i| exceeds its limit, u is "
           "scaled down uniformly (direction kept); 0 = no limit of the law's own");
}

ParamSpec max_condition_param() {
  return ParamSpec::number("max_condition").def(1e4).at_least(1.0)
      .doc("singular values of Â below σ_max/max_condition are damped (Tikhonov) instead of "
           "inverted, and the cycle is logged as near-singular");
}


}  // namespace softservo::controllers
