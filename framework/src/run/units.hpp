// The units of a run's coordinates, recorded in summary.json so a report can
// label every axis: η from each feature's Feature::unit(), x from each
// robot's declared speed limit.
#pragma once

#include "config/pipeline_config.hpp"
#include "run/pipeline.hpp"

#include <string>
#include <vector>

namespace softservo::host {

struct RunUnits {
  std::vector<std::string> eta_features;  // per η coordinate: the feature's plugin name ("point", "angle", ...)
  std::vector<std::string> eta_units;     // per η coordinate: Feature::unit() ("px", "rad", "" = dimensionless)
  // Per x coordinate: the robot's axis unit ("m", "rad"), "" when unknown.
  // A robot has no unit method; its unit is read from the unit of the
  // speed-limit parameter it declares (max_velocity or max_speed, e.g.
  // "m/s" -> "m"); a generic "x units/s" means unknown.
  std::vector<std::string> x_units;
};

RunUnits run_units(const PipelineConfig& cfg, const Pipeline& p);

}  // namespace softservo::host
