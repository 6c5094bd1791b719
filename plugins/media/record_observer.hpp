// `media.record` (`run --record DIR`): every camera frame the pipeline saw,
// raw and lossless, in the layout the `video` camera replays
// (frame_recorder.hpp). A frame is recorded once, however many cycles it
// stays the camera's newest.
//
// on_cycle copies a new frame into a slot of a PictureWriter
// (picture_writer.hpp); the writer thread creates the recording at the first
// frame and encodes the PNGs. In virtual time a full buffer makes the loop
// wait, so a recorded simulated run replays every frame; in wall-clock time
// the frame is dropped (the replay then holds the one before a little
// longer) and on_finish says how many were.
#pragma once

#include "frame_recorder.hpp"
#include "picture_writer.hpp"

#include <softservo/observer.hpp>

#include <memory>
#include <string>

namespace softservo::media {

class RecordObserver final : public Observer {
 public:
  static std::vector<ParamSpec> params();
  explicit RecordObserver(const Context& ctx);

  bool wants_frame() const override { return true; }
  void on_start(const ObserverView& view) override;
  void on_cycle(const ObserverView& view) override;
  void on_finish(const ObserverView& view) override;

 private:
  void write(const Picture& p);  // on the writer thread

  std::string name_;  // "[observers[0]] (media.record)", for the warning
  std::string dir_;
  PictureWriter writer_;
  std::int64_t last_index_ = -1;          // the last frame handed to the writer
  std::unique_ptr<FrameRecorder> files_;  // made and used by the writer thread
};

}  // namespace softservo::media
