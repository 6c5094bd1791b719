// `ros.camera`: frames from a sensor_msgs/Image topic, through
// image_transport (so a compressed transport works where its plugin is
// installed) and cv_bridge.
//
//   * The frame time is the image's header stamp, moved onto the loop clock
//     by its age: t_frame = t_grab − (now − stamp). A stamp of 0 (some
//     drivers leave it empty) counts as the time of arrival, and so does
//     every frame with stamp = "arrival" (a bag replayed without
//     /use_sim_time). The stamp used (s after log_epoch(), ros_node.hpp)
//     and the age go to the log (columns stamp, age).
//   * No new frame within `timeout` is a fault: grab() returns false and the
//     host stops the run (camera unplugged, driver dead, network gone).
//   * The subscription callback runs on the node's spinner thread and keeps
//     only the newest frame; grab() copies it out under a mutex, so it works
//     both on the host's acquisition thread (wall clock) and in the loop.
#pragma once

#include <softservo/camera.hpp>

#include <chrono>
#include <memory>
#include <mutex>
#include <string>

namespace softservo::ros_plugins {

class RosCamera final : public Camera {
 public:
  static std::vector<ParamSpec> params();
  explicit RosCamera(const Context& ctx);
  ~RosCamera() override;

  void start() override;
  bool grab(double t, Frame& out) override;
  int width() const override { return width_; }
  int height() const override { return height_; }

  std::vector<std::string> log_columns() const override { return {"stamp", "age"}; }
  void log_values(VectorRef out) const override;

  // Called by the subscription (spinner thread) with a decoded frame.
  void deliver(const cv::Mat& image, double stamp_s, double receive_s);

 private:
  struct Link;  // the ROS subscription (ros_camera.cpp)
  std::unique_ptr<Link> link_;
  std::string topic_, transport_, encoding_;
  double timeout_, master_timeout_;
  bool use_header_stamp_ = true;
  int width_ = 0, height_ = 0;

  mutable std::mutex mutex_;
  cv::Mat latest_;
  double latest_stamp_ = 0.0;  // s, ROS time of the image
  std::int64_t latest_seq_ = 0, delivered_seq_ = 0;
  std::chrono::steady_clock::time_point last_new_;
  std::int64_t next_index_ = 0;
  double last_t_ = -1e300;
  double log_stamp_ = 0.0, log_age_ = 0.0;
};

}  // namespace softservo::ros_plugins
