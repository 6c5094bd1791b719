// Declarations of the parameters of the passivity-based laws (their names,
// defaults and meanings are a contract: docs/architecture.md §4).
#pragma once

#include <softservo/params.hpp>

#include <vector>

namespace softservo::controllers {

// damping, slope, limit, max_velocity, max_condition, and iss_gain when
// `with_iss_gain`.
std::vector<ParamSpec> passivity_params(bool with_iss_gain);

}  // namespace softservo::controllers
