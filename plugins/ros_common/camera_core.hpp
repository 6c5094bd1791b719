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
//   * A message that breaks a rule of input_rules.hpp (its stamp, with
//     stamp = "header") or image_encoding.hpp (its encoding and layout), or
//     whose size differs from the first frame's, is refused: before the
//     first frame, start() fails with the reason; later, grab() returns
//     false and input_fault() gives the reason, so the host stops the run
//     on that fault. The first refusal is kept; later messages are ignored.
//   * The receive thread keeps only the newest frame; grab() copies it out
//     under a mutex, so it works both on the host's acquisition thread (wall
//     clock) and in the loop.
// No ROS header: each family's camera feeds it from its own subscription.
#pragma once

#include "image_encoding.hpp"
#include "input_rules.hpp"

#include <softservo/camera.hpp>
#include <softservo/settings.hpp>

#include <chrono>
#include <mutex>
#include <string>

namespace softservo::ros_common {

struct CameraSettings {
  std::string topic, encoding, stamp;
  double timeout = 1.0;
  StampRules stamps;  // with stamp = "header"
  static const SettingsSpec<CameraSettings>& spec();
};

class FrameMailbox {
 public:
  explicit FrameMailbox(const CameraSettings& s);

  // The receive thread: a message's pixels (decoded here), with its header
  // stamp and its arrival (wall_now()). A message that breaks a rule is
  // refused (above).
  void deliver(const ImageView& image, const Stamp& stamp, double receive_s);

  // start(): waits up to `timeout` for the first frame, polling the host's
  // stop request. Throws Error naming `who` and the topic (also when the
  // first message was refused), or Interrupted.
  void wait_first(const char* who);

  // [acquire] Camera::grab: a new frame into `out`, the last one again, or
  // false when none came within `timeout` or a message was refused.
  bool grab(double t, Frame& out);
  // [acquire] softservo::InputFault, on the thread that grabs: the refusal
  // grab() last saw, or nullptr.
  const char* input_fault() const { return fault_.empty() ? nullptr : fault_.c_str(); }
  int width() const { return width_; }
  int height() const { return height_; }
  // stamp (s after log_epoch()) and age (s) of the newest frame grabbed.
  void log_values(VectorRef out) const;

 private:
  using Clock = std::chrono::steady_clock;
  CameraSettings s_;
  bool use_header_stamp_;
  int width_ = 0, height_ = 0;  // the first frame's, set once under mutex_ (before wait_first returns)

  mutable std::mutex mutex_;
  cv::Mat latest_;
  double latest_stamp_ = 0.0;  // s since the epoch
  std::int64_t latest_seq_ = 0, delivered_seq_ = 0;
  std::string refused_;  // why a message was refused (the first one); "" while none was
  Clock::time_point last_new_{};
  std::int64_t next_index_ = 0;
  double last_t_ = -1e300;
  double log_stamp_ = 0.0, log_age_ = 0.0;
  std::string fault_;  // the grabbing thread's copy of refused_, for input_fault()
};

}  // namespace softservo::ros_common
