#include "ros2_points.hpp"

#include "dds_endpoint.hpp"
#include "geometry_msgs.h"
#include "ros2_settings.hpp"
#include "wall_clock.hpp"

namespace softservo::ros2 {

namespace {

struct PointsSettings {
  ros_common::PointsSettings common;
  std::string qos;
  static const SettingsSpec<PointsSettings>& spec() {
    using S = PointsSettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.include(&S::common, ros_common::PointsSettings::spec());
      declare_qos(s, &S::qos, "default", "points");
      return s;
    }();
    return spec;
  }
};

}  // namespace

std::vector<ParamSpec> Ros2Points::params() { return PointsSettings::spec().params(); }

Ros2Points::Ros2Points(const Context& ctx)
    : MailboxPoints(ctx.params.as<PointsSettings>().common), qos_(ctx.params.as<PointsSettings>().qos) {
  check_topic("topic", topic());
}

Ros2Points::~Ros2Points() = default;

void Ros2Points::init(const Frame*, const TrackContext&, PointSet& s) {
  static_assert(sizeof(geometry_msgs_msg_dds__Point32_) == 3 * sizeof(float), "Point32 is x, y, z floats");
  sub_ = std::make_unique<Subscription>(
      &geometry_msgs_msg_dds__PolygonStamped__desc, topic(), qos_named(qos_),
      [this](const void* sample, const dds_sample_info_t&) {
        const auto& m = *static_cast<const geometry_msgs_msg_dds__PolygonStamped_*>(sample);
        const auto& seq = m.polygon.points;
        points().deliver(seq._length ? &seq._buffer[0].x : nullptr, seq._length, 3,
                         {m.header.stamp.sec, m.header.stamp.nanosec}, ros_common::wall_now());
      },
      "ros2.points");
  points().init("ros2.points", s);
}

}  // namespace softservo::ros2
