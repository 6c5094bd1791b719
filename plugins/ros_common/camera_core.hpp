// What `ros.camera` and `ros2.camera` share: their common keys and the
// newest-frame mailbox between the transport's receive thread and grab().
//
//   * The frame time is the image's header stamp, moved onto the loop clock
//     by its age: t_frame = t_grab − (now − stamp). A stamp of 0 (some
//     drivers leave it empty) counts as the time of arrival, and so does
//     every frame with stamp = "arrival" (a bag replayed with its
//     recording's stamps). The stamp used (s after log_epoch()) and the age
//     go to the log (columns stamp, age).
//   * No new frame within `timeout` is a fault: grab() returns false and the
//     host stops the run (camera unplugged, driver dead, network gone).
//   * The receive thread keeps only the newest frame; grab() copies it out
//     under a mutex, so it works both on the host's acquisition thread (wall
//     clock) and in the loop.
// No ROS header: each family's camera feeds it from its own subscription.
#pragma once

#include "image_encoding.hpp"

#include <softservo/camera.hpp>
#include <softservo/settings.hpp>

#include <chrono>
#include <mutex>
#include <string>

namespace softservo::ros_common {

struct CameraSettings {
  std::string topic, encoding, stamp;
  double timeout = 1.0;
  static const SettingsSpec<CameraSettings>& spec();
};

class FrameMailbox {
 public:
  explicit FrameMailbox(const CameraSettings& s);

  // The receive thread: a message's pixels (decoded here) or an already
  // decoded frame, with its header stamp (s since the epoch; 0 = none) and
  // its arrival (wall_now()). An image that cannot be decoded is dropped,
  // and its reason kept for the timeout's error message.
  void deliver(const ImageView& image, double stamp_s, double receive_s);
  void deliver(const cv::Mat& image, double stamp_s, double receive_s);

  // start(): waits up to `timeout` for the first frame, polling the host's
  // stop request. Throws Error naming `who` and the topic, or Interrupted.
  void wait_first(const char* who);

  // [acquire] Camera::grab: a new frame into `out`, the last one again, or
  // false when none came within `timeout`.
  bool grab(double t, Frame& out);
  int width() const { return width_; }
  int height() const { return height_; }
  // stamp (s after log_epoch()) and age (s) of the newest frame grabbed.
  void log_values(VectorRef out) const;

 private:
  using Clock = std::chrono::steady_clock;
  CameraSettings s_;
  bool use_header_stamp_;
  int width_ = 0, height_ = 0;

  mutable std::mutex mutex_;
  cv::Mat latest_;
  double latest_stamp_ = 0.0;  // s since the epoch
  std::int64_t latest_seq_ = 0, delivered_seq_ = 0;
  std::string refused_;  // why the last undecodable message was dropped
  Clock::time_point last_new_{};
  std::int64_t next_index_ = 0;
  double last_t_ = -1e300;
  double log_stamp_ = 0.0, log_age_ = 0.0;
};

}  // namespace softservo::ros_common
