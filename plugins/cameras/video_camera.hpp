// video_camera.hpp — the `video` camera: a video file, an image sequence, or
// a recording made by `run --record DIR`.
//
// `path` is, in this order of checks:
//   * a folder holding `index.csv` — a recording (see frame_recorder.hpp in
//     the framework): every line `index,t,file`; frames are replayed with
//     their recorded index and timestamp, so a tracker fed the replay sees
//     exactly what it saw live;
//   * any other folder — its image files (png, jpg, jpeg, bmp, tif, tiff,
//     pgm, ppm) in name order;
//   * a name containing '%' — a printf pattern (frames/%06d.png) counted from
//     0, or from 1 when there is no frame 0, up to the first missing number;
//   * otherwise a video file opened with cv::VideoCapture.
// Frame n of a sequence or file is shown from t = n / fps (`fps`, or the
// file's own rate when 0; 30 for image sequences). grab(t) returns the newest
// frame whose time is <= t and ends the stream one frame interval after the
// last frame, unless `loop` starts it over (indices and times keep
// increasing).
#pragma once

#include "softservo/camera.hpp"

#include <opencv2/videoio.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace softservo::cameras {

class VideoCamera : public Camera {
 public:
  explicit VideoCamera(const Context& ctx);
  static std::vector<ParamSpec> params();

  void start() override;
  bool grab(double t, Frame& out) override;
  int width() const override { return width_; }
  int height() const override { return height_; }

  // Number of frames in one pass, and the duration of one pass (s); valid
  // after start().
  std::int64_t frame_count() const { return static_cast<std::int64_t>(times_.size()); }
  double pass_duration() const { return pass_; }

 private:
  bool load(std::int64_t i);  // makes current_ frame i of the pass
  // start()'s sources: each fills files_ (and times_, indices_ where the
  // source has them) and sets source_.
  void open_recording(const std::filesystem::path& dir);  // a folder with index.csv
  void open_folder(const std::filesystem::path& dir);     // a folder of images, by name
  void open_pattern();                                    // a printf pattern, from 0 or 1
  void open_video();                                      // a video file OpenCV decodes
  void preload_frames();                                  // cache_: every frame decoded once

  std::string path_;
  double fps_;
  bool loop_, preload_;

  enum class Source { Files, Video } source_ = Source::Files;
  std::vector<std::string> files_;     // Files: one per frame
  std::vector<double> times_;          // time of each frame in one pass
  std::vector<std::int64_t> indices_;  // index of each frame in one pass
  std::vector<cv::Mat> cache_;         // preload: every decoded frame
  cv::VideoCapture capture_;
  std::int64_t decoded_ = -1;  // Video: index in the file of current_
  cv::Mat current_;
  std::vector<unsigned char> bytes_;  // Files: encoded file, read without reallocating
  std::int64_t loaded_ = -1;
  double pass_ = 0.0;
  int width_ = 0, height_ = 0;
};

}  // namespace softservo::cameras
