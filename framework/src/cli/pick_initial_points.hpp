// `softservo run --pick`: the initial tracker points, clicked on the first
// camera frame before anything is commanded (observe/point_picker.hpp).
#pragma once

#include "config/pipeline_config.hpp"
#include "observe/point_picker.hpp"
#include "run/pipeline.hpp"

#include <memory>
#include <optional>
#include <string>

namespace softservo::host {

class Registry;

// The window --pick shows the first frame in: the softservo::PickWindow of
// a media.display component (plugins/media), made from the registry, which
// loads its library only now, so no window code is ever linked into the
// host. Throws Error without a graphical session, PluginError when no
// library offers the component.
std::shared_ptr<PickWindow> open_pick_window(const Registry& registry);

// How many points the user must pick: the tracker's own count (its `count`
// or `initial`), else one more than the largest point index a feature uses.
int points_to_pick(const Pipeline& p);

// Starts the world and the camera of `p` (never a robot), shows the first
// frame in `window` and returns the override that makes the clicked points
// the tracker's `initial_points` ("tracker.initial_points=[[u, v], ...]"), or nothing when
// the user cancelled. `p` is spent afterwards: the caller rebuilds the
// pipeline with the override, so the run starts exactly as a config with
// those points would. Throws Error when the pipeline has no camera or its
// tracker takes no `initial` points.
std::optional<std::string> pick_initial_points(const PipelineConfig& cfg, Pipeline& p, PickWindow& window);

}  // namespace softservo::host
