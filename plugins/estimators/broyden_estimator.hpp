// Estimator `broyden` — online estimation of the deformation Jacobian by the
// Broyden update rule (the paper's eq. 9, Section III-A-2) with gain Γ
// (`gain`, (0, 1]): small Γ makes Â(t) ≈ Â(t−δt), which filters sensor noise
// during slow tasks (the paper uses Γ = 0.01). Each correction is bounded by
// `max_correction`·‖Â‖_F (broyden_update.hpp).
//
// The filter, the noise-aware dead zone, the absolute bound, Â(0) and the
// Appendix's initialisation phase (B1 slow motion, B2 test motions) are the
// online estimators' shared machinery: online_estimator.hpp.
#pragma once

#include "estimators/broyden_update.hpp"
#include "estimators/online_estimator.hpp"

#include <vector>

namespace softservo::estimators {

struct BroydenOptions;  // its parameters (broyden_estimator.cpp)

class BroydenEstimator final : public OnlineEstimator {
 public:
  explicit BroydenEstimator(const Context& ctx);
  static std::vector<ParamSpec> params();

 private:
  BroydenEstimator(const Context& ctx, const BroydenOptions& options);
  RuleStep correct(VectorCRef deta_f, VectorCRef dx_f, double max_norm, int cycles, double weight) override;

  BroydenSettings settings_;
  double gain_;  // Γ of one cycle
  Vector innovation_;
};

}  // namespace softservo::estimators
