#include "ros2_camera.hpp"

#include "dds_endpoint.hpp"
#include "ros2_settings.hpp"
#include "sensor_msgs.h"
#include "wall_clock.hpp"

namespace softservo::ros2 {

namespace {

struct CameraSettings {
  ros_common::CameraSettings common;
  std::string qos;
  static const SettingsSpec<CameraSettings>& spec() {
    using S = CameraSettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.include(&S::common, ros_common::CameraSettings::spec());
      declare_qos(s, &S::qos, "sensor_data", "image");
      return s;
    }();
    return spec;
  }
};

}  // namespace

std::vector<ParamSpec> Ros2Camera::params() { return CameraSettings::spec().params(); }

Ros2Camera::Ros2Camera(const Context& ctx)
    : MailboxCamera(ctx.params.as<CameraSettings>().common), qos_(ctx.params.as<CameraSettings>().qos) {
  check_topic("topic", common().topic);
}

Ros2Camera::~Ros2Camera() = default;  // the subscription goes first: no callback after

void Ros2Camera::start() {
  sub_ = std::make_unique<Subscription>(
      &sensor_msgs_msg_dds__Image__desc, common().topic, qos_named(qos_),
      [this](const void* sample, const dds_sample_info_t&) {
        const auto& m = *static_cast<const sensor_msgs_msg_dds__Image_*>(sample);
        ros_common::ImageView v;
        v.width = m.width, v.height = m.height, v.step = m.step;
        v.encoding = m.encoding ? m.encoding : "";
        v.big_endian = m.is_bigendian != 0;
        v.data = m.data._buffer, v.size = m.data._length;
        frames().deliver(v, {m.header.stamp.sec, m.header.stamp.nanosec}, ros_common::wall_now());
      },
      "ros2.camera");
  frames().wait_first("ros2.camera");
}

}  // namespace softservo::ros2
