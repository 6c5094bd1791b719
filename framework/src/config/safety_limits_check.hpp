// The [safety] values that the declared ranges let through but that turn a
// limit off: an infinite max_velocity, max_acceleration, max_condition or
// max_invalid_time, a box corner at ±inf, or a box whose lower corner is
// not below its upper one. Each is refused at the key's file:line:col; a
// limit that is not wanted is left out, never written as infinity.
#pragma once

#include "config/pipeline_config.hpp"

namespace softservo::host {

// After check_per_coordinate (the counts are 1 or m).
void check_safety_limits(const PipelineConfig& cfg, int m);

}  // namespace softservo::host
