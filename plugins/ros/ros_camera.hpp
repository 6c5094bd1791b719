// `ros.camera`: frames from a sensor_msgs/Image topic, through
// image_transport (so a compressed transport works where its plugin is
// installed). The rules — the header stamp as frame time, no frame within
// `timeout` a fault, the newest frame kept — are ros_common's FrameMailbox
// (camera_core.hpp), the same as `ros2.camera`'s: ros_common's
// MailboxCamera; this class subscribes.
#pragma once

#include "mailbox_camera.hpp"

#include <memory>
#include <string>

namespace softservo::ros {

class RosCamera final : public ros_common::MailboxCamera {
 public:
  static std::vector<ParamSpec> params();
  explicit RosCamera(const Context& ctx);
  ~RosCamera() override;

  void start() override;

 private:
  struct Link;  // the ROS subscription (ros_camera.cpp)
  std::unique_ptr<Link> link_;
  std::string transport_;
  double master_timeout_;
};

}  // namespace softservo::ros
