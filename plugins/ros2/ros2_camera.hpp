// `ros2.camera`: frames from a ROS 2 sensor_msgs/msg/Image topic (DDS
// topic rt/<topic>, type sensor_msgs::msg::dds_::Image_), subscribed with
// ROS 2's sensor-data QoS by default (best effort, keep last 5: it matches
// both best-effort and reliable image publishers). The rules — the header
// stamp as frame time, no frame within `timeout` a fault, the newest frame
// kept — are ros_common's FrameMailbox (camera_core.hpp), the same as
// `ros.camera`'s.
#pragma once

#include "camera_core.hpp"

#include <softservo/camera.hpp>
#include <softservo/input_fault.hpp>

#include <memory>
#include <string>

namespace softservo::ros2_plugins {

class Subscription;

class Ros2Camera final : public Camera, public InputFault {
 public:
  static std::vector<ParamSpec> params();
  explicit Ros2Camera(const Context& ctx);
  ~Ros2Camera() override;

  void start() override;
  bool grab(double t, Frame& out) override { return frames_.grab(t, out); }
  int width() const override { return frames_.width(); }
  int height() const override { return frames_.height(); }
  const char* input_fault() const noexcept override { return frames_.input_fault(); }

  std::vector<std::string> log_columns() const override { return {"stamp", "age"}; }
  void log_values(VectorRef out) const override { frames_.log_values(out); }

 private:
  ros_common::CameraSettings common_;
  std::string qos_;
  ros_common::FrameMailbox frames_;
  std::unique_ptr<Subscription> sub_;
};

}  // namespace softservo::ros2_plugins
