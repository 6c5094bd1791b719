// The opt-in observers of `softservo run`: --video, --snapshot, --record.
// They run in the loop but are tools, not part of the real-time path: each
// catches its own errors, reports them once on stderr and then stays quiet,
// so a full disk never stops a robot mid-task.
#pragma once

#include "media/frame_recorder.hpp"
#include "observe/image_clock.hpp"
#include "observe/overlay.hpp"

#include <opencv2/videoio.hpp>

#include <memory>
#include <string>

namespace softservo::host {

// Writes every newly grabbed frame (or, without a camera, one canvas per
// 1/fps of loop time) with the overlay into a video file.
class VideoObserver final : public CycleObserver {
 public:
  VideoObserver(const PipelineConfig& cfg, std::string path, double fps = 30.0);
  void on_start(const View& v) override { on_cycle(v); }
  void on_cycle(const View& v) override;
  void on_finish(const View&) override;
  long frames() const { return frames_; }

 private:
  Overlay overlay_;
  std::string path_;
  ImageClock clock_;
  cv::VideoWriter writer_;
  cv::Mat canvas_;
  long frames_ = 0;
  bool failed_ = false;
};

// first.png and last.png (with the overlay) in a directory.
class SnapshotObserver final : public CycleObserver {
 public:
  SnapshotObserver(const PipelineConfig& cfg, std::string dir);
  void on_start(const View& v) override { save(v, "first.png"); }
  void on_cycle(const View& v) override { last_ = v.t; }
  void on_finish(const View& v) override { save(v, "last.png"); }

 private:
  void save(const View& v, const char* name);
  Overlay overlay_;
  std::string dir_;
  double last_ = 0.0;
};

// Every frame the pipeline saw, for replay by the `video` camera.
class RecordObserver final : public CycleObserver {
 public:
  explicit RecordObserver(const std::string& dir) : recorder_(dir) {}
  void on_start(const View& v) override { on_cycle(v); }
  void on_cycle(const View& v) override;
  void on_finish(const View&) override { recorder_.close(); }
  std::int64_t frames() const { return recorder_.frames_written(); }

 private:
  run::FrameRecorder recorder_;
  bool failed_ = false;
};

}  // namespace softservo::host

namespace softservo::host {

// A live window of the overlay (needs a display; refuses to start without).
class DisplayObserver final : public CycleObserver {
 public:
  explicit DisplayObserver(const PipelineConfig& cfg);
  void on_start(const View& v) override { on_cycle(v); }
  void on_cycle(const View& v) override;
  void on_finish(const View&) override;

 private:
  Overlay overlay_;
  ImageClock clock_;
  cv::Mat canvas_;
};

}  // namespace softservo::host
