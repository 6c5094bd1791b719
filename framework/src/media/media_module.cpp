#include "media/media_module.hpp"

#include "cli/pick_initial_points.hpp"
#include "media/observers.hpp"

namespace softservo::host {

namespace {

CycleObserver* video(const PipelineConfig& cfg, const std::string& path) { return new VideoObserver(cfg, path); }
CycleObserver* snapshot(const PipelineConfig& cfg, const std::string& dir) { return new SnapshotObserver(cfg, dir); }
CycleObserver* record(const std::string& dir) { return new RecordObserver(dir); }
CycleObserver* display(const PipelineConfig& cfg) { return new DisplayObserver(cfg); }

bool pick(const PipelineConfig& cfg, Pipeline& p, std::string& picked) {
  HighGuiPickWindow window;
  auto points = pick_initial_points(cfg, p, window);
  if (!points) return false;
  picked = *points;
  return true;
}

const MediaEntryPoints kEntryPoints{kMediaVersion, video, snapshot, record, display, pick};

}  // namespace

}  // namespace softservo::host

extern "C" const softservo::host::MediaEntryPoints* softservo_media_entry_points() {
  return &softservo::host::kEntryPoints;
}
