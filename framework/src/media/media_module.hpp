// The entry points of libsoftservo-media, the part of the host that writes
// images and videos and opens windows (--video, --snapshot, --record,
// --display, --pick). OpenCV's imgcodecs, videoio and highgui pull in about
// 240 libraries (FFmpeg, GStreamer, Qt): linked into the host they took
// ~0.3 s to load before main() could install its signal handler, so a
// Ctrl-C in that window left no outputs. The host loads
// this module with dlopen only when one of those options asks for it
// (cli/media.hpp); it is built from the same tree with the same compiler,
// so C++ types cross the boundary as they are.
#pragma once

#include "config/pipeline_config.hpp"
#include "run/loop.hpp"

#include <string>

namespace softservo::host {

struct MediaEntryPoints {
  int version;  // kMediaVersion of the module's build
  CycleObserver* (*video)(const PipelineConfig& cfg, const std::string& path);
  CycleObserver* (*snapshot)(const PipelineConfig& cfg, const std::string& dir);
  CycleObserver* (*record)(const std::string& dir);
  CycleObserver* (*display)(const PipelineConfig& cfg);
  // The --pick session in a HighGUI window: false when the user cancelled,
  // else `picked` is the --set override of the picked points.
  bool (*pick)(const PipelineConfig& cfg, Pipeline& p, std::string& picked);
};

constexpr int kMediaVersion = 1;

}  // namespace softservo::host

// The one symbol the host looks up.
extern "C" const softservo::host::MediaEntryPoints* softservo_media_entry_points();
