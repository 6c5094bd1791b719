#include "estimators/broyden_estimator.hpp"

namespace softservo::estimators {

std::vector<ParamSpec> BroydenEstimator::params() {
  return with_common_params({
      ParamSpec::number("gain").def(0.01).range_open_closed(0.0, 1.0)
          .doc("Broyden gain Γ of eq. (9): 1 = follow each observation fully, small = smooth, "
               "noise-rejecting estimate (the paper uses 0.01)"),
      ParamSpec::number("max_correction").def(0.1).above(0.0)
          .doc("bound on one update's correction, as a fraction of ‖Â‖_F (guards the small-δx / "
               "large-δη case)"),
  });
}

BroydenEstimator::BroydenEstimator(const Context& ctx) : OnlineEstimator(ctx, "broyden") {
  settings_.gain = ctx.params.get_double("gain");
  settings_.min_step = ctx.params.get_double("min_step");
  settings_.max_correction = ctx.params.get_double("max_correction");
  innovation_ = Vector::Zero(m_);
}

RuleStep BroydenEstimator::correct(VectorCRef deta_f, VectorCRef dx_f, double max_norm) {
  settings_.max_norm = max_norm;
  switch (broyden_update(A_, deta_f, dx_f, settings_, innovation_)) {
    case BroydenStep::Updated: return RuleStep::Updated;
    case BroydenStep::Bounded: return RuleStep::Bounded;
    default: return RuleStep::Skipped;
  }
}

}  // namespace softservo::estimators
