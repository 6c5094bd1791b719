// The part of validation that needs m, the task dimension: every value
// declared per_coordinate() (safety limits and box, task tolerance, a law's
// limit and damping, an estimator's exploration speeds, ...) has one entry
// for all coordinates or exactly m. It runs over every table the resolver
// recorded, host tables and components alike, once the features have fixed
// m and before any estimator, controller or robot is made.
#pragma once

#include "config/pipeline_config.hpp"

namespace softservo::host {

// Throws LocatedError at the key's file:line:col for the first value of
// another count.
void check_per_coordinate(const PipelineConfig& cfg, int m);

}  // namespace softservo::host
