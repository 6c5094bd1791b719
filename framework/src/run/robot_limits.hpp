// What bounds each robot's commands when the pipeline states no limit: the
// robot's own declaration (Robot::max_velocity(), softservo/workspace.hpp),
// which the safety layer applies by default (run/safety.hpp). A robot that
// declares no speed limit, in a pipeline whose [safety] sets no
// max_velocity, is bounded by nothing but its law: the host warns, naming
// it (and saying whether a workspace bounds it), at validate and at run, and
// runs it. Not a refusal: the SDK's Robot::max_velocity() defaults to
// infinity, so that would refuse every such robot built before the
// workspace minor, and the mock robot's tests of the piping need no limit.
#pragma once

#include "config/pipeline_config.hpp"

#include <string>
#include <vector>

namespace softservo::host {

struct Pipeline;

// One line per robot whose velocity limit comes from nowhere, e.g.
// "[robots[0]] (mock) declares no velocity limit and no workspace, and
// [safety] sets no max_velocity and no box_min/box_max: ..."; empty when
// every robot's speed is bounded.
std::vector<std::string> unbounded_robots(const PipelineConfig& cfg, const Pipeline& p);

}  // namespace softservo::host
