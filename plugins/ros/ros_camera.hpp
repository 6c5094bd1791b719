// `ros.camera`: frames from a sensor_msgs/Image topic, through
// image_transport (so a compressed transport works where its plugin is
// installed). The rules — the header stamp as frame time, no frame within
// `timeout` a fault, the newest frame kept — are ros_common's FrameMailbox
// (camera_core.hpp), the same as `ros2.camera`'s.
#pragma once

#include "camera_core.hpp"

#include <softservo/camera.hpp>
#include <softservo/input_fault.hpp>

#include <memory>
#include <string>

namespace softservo::ros_plugins {

class RosCamera final : public Camera, public InputFault {
 public:
  static std::vector<ParamSpec> params();
  explicit RosCamera(const Context& ctx);
  ~RosCamera() override;

  void start() override;
  bool grab(double t, Frame& out) override { return frames_.grab(t, out); }
  int width() const override { return frames_.width(); }
  int height() const override { return frames_.height(); }
  const char* input_fault() const noexcept override { return frames_.input_fault(); }

  std::vector<std::string> log_columns() const override { return {"stamp", "age"}; }
  void log_values(VectorRef out) const override { frames_.log_values(out); }

  // The subscription's hand-over (tests deliver frames through it too).
  ros_common::FrameMailbox& frames() { return frames_; }

 private:
  struct Link;  // the ROS subscription (ros_camera.cpp)
  std::unique_ptr<Link> link_;
  ros_common::CameraSettings common_;
  std::string transport_;
  double master_timeout_;
  ros_common::FrameMailbox frames_;
};

}  // namespace softservo::ros_plugins
