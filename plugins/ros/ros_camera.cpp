#include "ros_camera.hpp"

#include "ros_node.hpp"
#include "wall_clock.hpp"

#include <softservo/error.hpp>
#include <softservo/settings.hpp>

#include <image_transport/image_transport.h>
#include <ros/ros.h>

namespace softservo::ros {

namespace {

struct CameraSettings {
  ros_common::CameraSettings common;
  std::string transport;
  double master_timeout;
  static const SettingsSpec<CameraSettings>& spec() {
    using S = CameraSettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.include(&S::common, ros_common::CameraSettings::spec());
      s.field("transport", &S::transport)
          .def("raw")
          .one_of({"raw", "compressed", "theora"})
          .doc("image_transport transport; other than raw needs its transport plugin installed");
      s.field("master_timeout", &S::master_timeout)
          .def(5.0)
          .range(0.0, 120.0)
          .unit("s")
          .doc("wait at start() for the ROS master (ROS_MASTER_URI)");
      return s;
    }();
    return spec;
  }
};

}  // namespace

struct RosCamera::Link {
  std::unique_ptr<::ros::NodeHandle> nh;
  std::unique_ptr<image_transport::ImageTransport> it;
  image_transport::Subscriber sub;
};

std::vector<ParamSpec> RosCamera::params() { return CameraSettings::spec().params(); }

RosCamera::RosCamera(const Context& ctx) : MailboxCamera(ctx.params.as<CameraSettings>().common) {
  const auto conf = ctx.params.as<CameraSettings>();
  transport_ = conf.transport;
  master_timeout_ = conf.master_timeout;
}

RosCamera::~RosCamera() {
  if (link_) link_->sub.shutdown();  // no callback runs after this returns
}

void RosCamera::start() {
  ensure_node(master_timeout_, "ros.camera");
  link_ = std::make_unique<Link>();
  link_->nh = std::make_unique<::ros::NodeHandle>();
  link_->it = std::make_unique<image_transport::ImageTransport>(*link_->nh);
  try {
    link_->sub = link_->it->subscribe(
        common().topic, 2,
        [this](const sensor_msgs::ImageConstPtr& msg) {
          ros_common::ImageView v;
          v.width = msg->width, v.height = msg->height, v.step = msg->step;
          v.encoding = msg->encoding;
          v.big_endian = msg->is_bigendian != 0;
          v.data = msg->data.data(), v.size = msg->data.size();
          frames().deliver(v, {msg->header.stamp.sec, msg->header.stamp.nsec}, ros_common::wall_now());
        },
        ::ros::VoidPtr(), image_transport::TransportHints(transport_));
  } catch (const std::exception& e) {
    throw Error("ros.camera: cannot subscribe to " + common().topic + " (" + transport_ + "): " + e.what());
  }
  frames().wait_first("ros.camera");
}

}  // namespace softservo::ros
