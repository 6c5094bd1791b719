#include "ros_points.hpp"

#include "ros_node.hpp"
#include "wall_clock.hpp"

#include <softservo/settings.hpp>

#include <geometry_msgs/PolygonStamped.h>
#include <ros/ros.h>

namespace softservo::ros {

namespace {

struct PointsSettings {
  ros_common::PointsSettings common;
  double master_timeout;
  static const SettingsSpec<PointsSettings>& spec() {
    using S = PointsSettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.include(&S::common, ros_common::PointsSettings::spec());
      s.field("master_timeout", &S::master_timeout)
          .def(5.0)
          .range(0.0, 120.0)
          .unit("s")
          .doc("wait at init() for the ROS master (ROS_MASTER_URI)");
      return s;
    }();
    return spec;
  }
};

}  // namespace

struct RosPoints::Link {
  std::unique_ptr<::ros::NodeHandle> nh;
  ::ros::Subscriber sub;
};

std::vector<ParamSpec> RosPoints::params() { return PointsSettings::spec().params(); }

RosPoints::RosPoints(const Context& ctx)
    : MailboxPoints(ctx.params.as<PointsSettings>().common),
      master_timeout_(ctx.params.as<PointsSettings>().master_timeout) {}

RosPoints::~RosPoints() {
  if (link_) link_->sub.shutdown();
}

void RosPoints::init(const Frame*, const TrackContext&, PointSet& s) {
  ensure_node(master_timeout_, "ros.points");
  link_ = std::make_unique<Link>();
  link_->nh = std::make_unique<::ros::NodeHandle>();
  static_assert(sizeof(geometry_msgs::Point32) == 3 * sizeof(float), "Point32 is x, y, z floats");
  link_->sub = link_->nh->subscribe<geometry_msgs::PolygonStamped>(
      topic(), 4,
      [this](const geometry_msgs::PolygonStamped::ConstPtr& m) {
        const auto& p = m->polygon.points;
        points().deliver(p.empty() ? nullptr : &p[0].x, p.size(), 3, {m->header.stamp.sec, m->header.stamp.nsec},
                         ros_common::wall_now());
      },
      ::ros::VoidConstPtr(), ::ros::TransportHints().tcpNoDelay());
  points().init("ros.points", s);
}

}  // namespace softservo::ros
