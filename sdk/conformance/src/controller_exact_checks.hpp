// The controller checks that need bit-exact answers: the same u for the
// same inputs (determinism), and the velocity limit over many random limits
// and peaks compared exactly as the host's guard compares (|u_i| > limit).
#pragma once

#include "kit.hpp"

namespace softservo::conformance::detail {

// Random, non-power-of-two limits and peaks: `trials` laws built with
// max_velocity = L, each updated open-loop at Δη of random size on a random
// plant. `over` counts updates with some |u_i| > L (exactly).
struct LimitTrials {
  int trials = 0, updates = 0, over = 0, limited = 0;
  double worst_excess = 0.0;  // max (|u_i| − L) / L
  std::string first;          // the first case over the limit
  std::string error;          // a law that did not construct
};
LimitTrials velocity_limit_trials(const ComponentInfo& info, const ParamSpec& spec, const Params& defaults, int m,
                                  const Options& opt);
// "; 1200 random limits: ..." for the velocity-limit line.
std::string describe(const LimitTrials& t);

// The deterministic check (controller_checks()).
void check_controller_deterministic(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r);

}  // namespace softservo::conformance::detail
