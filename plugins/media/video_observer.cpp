#include "video_observer.hpp"

#include "output_path.hpp"
#include "video_format.hpp"

#include <softservo/error.hpp>
#include <softservo/settings.hpp>

#include <filesystem>
#include <iostream>
#include <system_error>

namespace softservo::media {

namespace {

struct VideoSettings {
  std::string path;
  int buffer = 0;
  static const SettingsSpec<VideoSettings>& spec() {
    static const auto spec = [] {
      SettingsSpec<VideoSettings> s;
      s.field("path", &VideoSettings::path)
          .def("video.avi")
          .doc("the video file (.avi: Motion-JPEG, .mp4: MPEG-4); relative to the run's output directory");
      s.field("buffer", &VideoSettings::buffer)
          .def(16)
          .range(1, 1024)
          .unit("frames")
          .doc(
              "pictures queued for the encoder thread (preallocated); when full, virtual time waits for it and "
              "wall-clock time drops the picture");
      return s;
    }();
    return spec;
  }
};

}  // namespace

std::vector<ParamSpec> VideoObserver::params() { return VideoSettings::spec().params(); }

VideoObserver::VideoObserver(const Context& ctx)
    : name_("[" + ctx.instance + "] (media.video)"),
      writer_(static_cast<std::size_t>(ctx.params.as<VideoSettings>().buffer), ctx.clock) {
  const auto s = ctx.params.as<VideoSettings>();
  if (s.path.empty()) throw ConfigError("path", "give the video's file name, e.g. run.avi");
  path_ = output_path(ctx, s.path);
  if (!can_write_video_named(path_, kFps))
    throw ConfigError("path", "cannot write a video of that name (use a .avi or .mp4 file name)");
}

void VideoObserver::on_start(const ObserverView& view) {
  const auto parent = std::filesystem::path(path_).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  if (ec) throw Error("cannot create " + parent.string() + " for " + path_ + ": " + ec.message());
  writer_.start([this](const Picture& p) { write(p); });
  on_cycle(view);
}

void VideoObserver::on_cycle(const ObserverView& view) {
  if (!view.overlay) return;
  if (!writer_.push(*view.overlay, view.cycle, view.t)) throw Error(writer_.error());
}

void VideoObserver::write(const Picture& p) {
  if (!video_.isOpened() && !video_.open(path_, video_fourcc(path_), kFps, p.image.size(), true))
    throw Error("cannot open a video writer for " + path_);
  video_.write(p.image);
}

void VideoObserver::on_finish(const ObserverView&) {
  writer_.finish();
  video_.release();
  if (writer_.failed()) throw Error(writer_.error());
  if (writer_.dropped() > 0)
    std::cerr << "warning: " << name_ << " " << path_ << ": " << writer_.dropped() << " of " << writer_.pushed()
              << " pictures dropped: the encoder fell behind the wall clock (buffer = " << writer_.capacity() << ")\n";
}

}  // namespace softservo::media
