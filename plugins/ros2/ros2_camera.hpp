// `ros2.camera`: frames from a ROS 2 sensor_msgs/msg/Image topic (DDS
// topic rt/<topic>, type sensor_msgs::msg::dds_::Image_), subscribed with
// ROS 2's sensor-data QoS by default (best effort, keep last 5: it matches
// both best-effort and reliable image publishers). The rules — the header
// stamp as frame time, no frame within `timeout` a fault, the newest frame
// kept — are ros_common's FrameMailbox (camera_core.hpp), the same as
// `ros.camera`'s: ros_common's MailboxCamera; this class subscribes.
#pragma once

#include "mailbox_camera.hpp"

#include <memory>
#include <string>

namespace softservo::ros2 {

class Subscription;

class Ros2Camera final : public ros_common::MailboxCamera {
 public:
  static std::vector<ParamSpec> params();
  explicit Ros2Camera(const Context& ctx);
  ~Ros2Camera() override;

  void start() override;

 private:
  std::string qos_;
  std::unique_ptr<Subscription> sub_;  // destroyed before the mailbox: no callback after
};

}  // namespace softservo::ros2
