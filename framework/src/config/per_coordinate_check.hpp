// The part of validation that needs the dimensions: every value declared
// per_coordinate() has one entry for all coordinates or exactly m, the task
// dimension (task tolerance, a law's limit and damping, ...), or, declared
// per_robot_coordinate(), exactly n, the robot dimension (safety limits and
// box, a law's max_velocity, an estimator's exploration speeds). It runs
// over every table the resolver recorded, host tables and components alike:
// once the features have fixed m (n = 0: the robot keys wait), and again
// once the robots have fixed n, before any estimator or controller is made.
#pragma once

#include "config/pipeline_config.hpp"

namespace softservo::host {

// Throws LocatedError at the key's file:line:col for the first value of
// another count.
void check_per_coordinate(const PipelineConfig& cfg, int m, int n);

}  // namespace softservo::host
