// device_camera.hpp — the `device` camera: a V4L2 camera through OpenCV
// (the paper's Logitech C210 webcam at 30 fps).
//
// A capture thread reads frames as the driver delivers them, so the control
// loop never waits for the camera: grab() copies the newest frame (same
// buffer size each time: no allocation) or, when no new frame has arrived,
// keeps the last one. A frame's time is the loop time at which grab() first
// returned it minus its age (how long ago the thread received it), made
// strictly increasing.
#pragma once

#include "softservo/camera.hpp"

#include <opencv2/videoio.hpp>

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <thread>

namespace softservo::cameras {

class DeviceCamera : public Camera {
 public:
  explicit DeviceCamera(const Context& ctx);
  ~DeviceCamera() override;
  static std::vector<ParamSpec> params();

  void start() override;
  bool grab(double t, Frame& out) override;
  int width() const override { return width_; }
  int height() const override { return height_; }

 private:
  void run();
  void stop();

  std::string device_;  // "/dev/videoN" or "N"
  int req_width_, req_height_;
  double req_fps_;
  double timeout_;

  cv::VideoCapture capture_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> failed_{false};
  std::mutex mutex_;
  cv::Mat latest_;                                     // guarded by mutex_
  std::int64_t latest_seq_ = -1;                       // guarded by mutex_
  std::chrono::steady_clock::time_point latest_time_;  // guarded by mutex_
  std::int64_t delivered_seq_ = -1;
  std::int64_t next_index_ = 0;
  double last_t_ = -1e300;
  std::chrono::steady_clock::time_point last_new_;
  int width_ = 0, height_ = 0;
};

// "/dev/video2" -> 2, "2" -> 2; -1 when it names no V4L2 index.
int device_index(const std::string& device);

}  // namespace softservo::cameras
