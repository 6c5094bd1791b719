#include "record_observer.hpp"

#include "output_path.hpp"

#include <softservo/error.hpp>
#include <softservo/settings.hpp>

#include <iostream>

namespace softservo::media {

namespace {

struct RecordSettings {
  std::string dir;
  int buffer = 0;
  static const SettingsSpec<RecordSettings>& spec() {
    static const auto spec = [] {
      SettingsSpec<RecordSettings> s;
      s.field("dir", &RecordSettings::dir)
          .def("frames")
          .doc("directory of the recording (frame_*.png, index.csv); relative to the run's output directory");
      s.field("buffer", &RecordSettings::buffer)
          .def(16)
          .range(1, 1024)
          .unit("frames")
          .doc(
              "frames queued for the PNG writer thread (preallocated); when full, virtual time waits for it and "
              "wall-clock time drops the frame");
      return s;
    }();
    return spec;
  }
};

}  // namespace

std::vector<ParamSpec> RecordObserver::params() { return RecordSettings::spec().params(); }

RecordObserver::RecordObserver(const Context& ctx)
    : name_("[" + ctx.instance + "] (media.record)"),
      writer_(static_cast<std::size_t>(ctx.params.as<RecordSettings>().buffer), ctx.clock) {
  const auto s = ctx.params.as<RecordSettings>();
  if (s.dir.empty()) throw ConfigError("dir", "give the recording's directory, e.g. frames");
  dir_ = output_path(ctx, s.dir);
}

void RecordObserver::on_start(const ObserverView& view) {
  writer_.start([this](const Picture& p) { write(p); });
  on_cycle(view);
}

void RecordObserver::on_cycle(const ObserverView& view) {
  if (!view.frame || view.frame->image.empty() || view.frame->index == last_index_) return;
  last_index_ = view.frame->index;
  if (!writer_.push(view.frame->image, view.frame->index, view.frame->t)) throw Error(writer_.error());
}

void RecordObserver::write(const Picture& p) {
  if (!files_) files_ = std::make_unique<FrameRecorder>(dir_);  // throws: the recording fails
  if (!files_->record(Frame{p.image, p.t, p.index})) throw Error(files_->error());
}

void RecordObserver::on_finish(const ObserverView&) {
  writer_.finish();
  if (files_) files_->close();
  if (writer_.failed()) throw Error(writer_.error());
  if (writer_.dropped() > 0)
    std::cerr << "warning: " << name_ << " " << dir_ << ": " << writer_.dropped() << " of " << writer_.pushed()
              << " frames dropped: the PNG writer fell behind the wall clock (buffer = " << writer_.capacity() << ")\n";
}

}  // namespace softservo::media
