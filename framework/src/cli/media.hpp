// The host's side of libsoftservo-media (media/media_module.hpp): loaded
// on first use, from the lib/ directory next to the host's bin/ (build tree
// and install alike), and kept loaded for the process's life (the
// observers it makes live in its code). Throws Error naming the module and
// the reason when it cannot be loaded.
#pragma once

#include "config/pipeline_config.hpp"
#include "run/loop.hpp"

#include <memory>
#include <optional>
#include <string>

namespace softservo::host::media {

std::unique_ptr<CycleObserver> video_observer(const PipelineConfig& cfg, const std::string& path);
std::unique_ptr<CycleObserver> snapshot_observer(const PipelineConfig& cfg, const std::string& dir);
std::unique_ptr<CycleObserver> record_observer(const std::string& dir);
std::unique_ptr<CycleObserver> display_observer(const PipelineConfig& cfg);
// The --pick session: the override of the picked points, or nothing when cancelled.
std::optional<std::string> pick_initial_points_in_window(const PipelineConfig& cfg, Pipeline& p);

}  // namespace softservo::host::media
