#include "ros_telemetry.hpp"

#include "ros_node.hpp"

#include <softservo/settings.hpp>

#include <cv_bridge/cv_bridge.h>
#include <geometry_msgs/PolygonStamped.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <std_msgs/Float64.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <limits>

namespace softservo::ros {

namespace {

struct TelemetrySettings {
  ros_common::TelemetrySettings common;
  double master_timeout;
  static const SettingsSpec<TelemetrySettings>& spec() {
    using S = TelemetrySettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.include(&S::common, ros_common::TelemetrySettings::spec());
      s.field("master_timeout", &S::master_timeout)
          .def(5.0)
          .range(0.0, 120.0)
          .unit("s")
          .doc("wait at the run's start for the ROS master (ROS_MASTER_URI); none: this observer is disabled");
      return s;
    }();
    return spec;
  }
};

// A vector as a Float64MultiArray with one dimension.
void fill(std_msgs::Float64MultiArray& m, const Vector& v, const char* label) {
  m.layout.dim.resize(1);
  m.layout.dim[0].label = label;
  m.layout.dim[0].size = static_cast<unsigned>(v.size());
  m.layout.dim[0].stride = static_cast<unsigned>(v.size());
  m.data.assign(v.data(), v.data() + v.size());
}

// A matrix row-major, with dims rows and cols (the convention of
// std_msgs/MultiArrayLayout: stride of dim 0 = rows × cols).
void fill(std_msgs::Float64MultiArray& m, const Matrix& a) {
  const auto rows = static_cast<unsigned>(a.rows()), cols = static_cast<unsigned>(a.cols());
  m.layout.dim.resize(2);
  m.layout.dim[0].label = "rows", m.layout.dim[0].size = rows, m.layout.dim[0].stride = rows * cols;
  m.layout.dim[1].label = "cols", m.layout.dim[1].size = cols, m.layout.dim[1].stride = cols;
  m.data.resize(static_cast<std::size_t>(rows) * cols);
  for (unsigned i = 0; i < rows; ++i)
    for (unsigned j = 0; j < cols; ++j) m.data[i * cols + j] = a(i, j);
}

void fill(visualization_msgs::Marker& out, const ros_common::Marker& m, const std_msgs::Header& h) {
  out.header = h;
  out.ns = m.ns, out.id = m.id, out.type = m.type, out.action = m.action;
  out.pose.orientation.w = 1.0;
  out.scale.x = out.scale.y = out.scale.z = m.scale;
  out.color.r = m.rgba[0], out.color.g = m.rgba[1], out.color.b = m.rgba[2], out.color.a = m.rgba[3];
  out.text = m.text;
  out.points.clear();
  if (m.type == ros_common::Marker::Text) {
    if (m.xyz.size() >= 3)
      out.pose.position.x = m.xyz[0], out.pose.position.y = m.xyz[1], out.pose.position.z = m.xyz[2];
    return;
  }
  for (std::size_t i = 0; i + 2 < m.xyz.size(); i += 3) {
    geometry_msgs::Point p;
    p.x = m.xyz[i], p.y = m.xyz[i + 1], p.z = m.xyz[i + 2];
    out.points.push_back(p);
  }
}

}  // namespace

struct RosTelemetry::Link {
  std::unique_ptr<::ros::NodeHandle> nh;
  std::unique_ptr<image_transport::ImageTransport> it;
  ::ros::Publisher eta, error, target, u, x, p, A, H, t, points, state, markers;
  image_transport::Publisher overlay;
};

std::vector<ParamSpec> RosTelemetry::params() { return TelemetrySettings::spec().params(); }

RosTelemetry::RosTelemetry(const Context& ctx)
    : TelemetryCore(ctx.params.as<TelemetrySettings>().common),
      master_timeout_(ctx.params.as<TelemetrySettings>().master_timeout) {}

RosTelemetry::~RosTelemetry() { stop_thread(); }  // then the publishers go with link_

void RosTelemetry::connect() {
  ensure_node(master_timeout_, "ros.telemetry");
  link_ = std::make_unique<Link>();
  link_->nh = std::make_unique<::ros::NodeHandle>();
  auto& nh = *link_->nh;
  auto array = [&](const char* name) { return nh.advertise<std_msgs::Float64MultiArray>(topic(name), 10); };
  link_->eta = array("eta"), link_->error = array("err"), link_->target = array("target");
  link_->u = array("u"), link_->x = array("x"), link_->p = array("p"), link_->A = array("A");
  link_->H = nh.advertise<std_msgs::Float64>(topic("H"), 10);
  link_->t = nh.advertise<std_msgs::Float64>(topic("t"), 10);
  link_->points = nh.advertise<geometry_msgs::PolygonStamped>(topic("points"), 10);
  link_->state = nh.advertise<std_msgs::String>(topic("state"), 1, /*latch=*/true);
  if (settings().markers.enabled) link_->markers = nh.advertise<visualization_msgs::MarkerArray>(topic("markers"), 10);
  if (settings().overlay) {
    link_->it = std::make_unique<image_transport::ImageTransport>(nh);
    link_->overlay = link_->it->advertise(topic("overlay"), 2);
  }
}

bool RosTelemetry::state_subscribed() { return link_ && link_->state.getNumSubscribers() > 0; }

void RosTelemetry::publish(const ros_common::TelemetrySample& s, bool state_changed,
                           const std::vector<ros_common::Marker>& markers) {
  auto& l = *link_;
  std_msgs::Float64MultiArray m;
  fill(m, s.eta, "eta"), l.eta.publish(m);
  fill(m, s.error, "err"), l.error.publish(m);
  fill(m, s.target, "target"), l.target.publish(m);
  fill(m, s.u, "u"), l.u.publish(m);
  fill(m, s.x, "x"), l.x.publish(m);
  fill(m, s.p, "p"), l.p.publish(m);
  fill(m, s.jacobian), l.A.publish(m);
  std_msgs::Float64 f;
  f.data = s.energy, l.H.publish(f);
  f.data = s.t, l.t.publish(f);
  geometry_msgs::PolygonStamped poly;
  poly.header.stamp = ::ros::Time::now();
  poly.header.seq = static_cast<std::uint32_t>(std::max(0L, s.cycle));
  for (int i = 0; i < s.points.size(); ++i) {
    geometry_msgs::Point32 q;
    const bool ok = s.points.valid[static_cast<std::size_t>(i)] != 0;
    q.x = ok ? static_cast<float>(s.points.uv(2 * i)) : std::numeric_limits<float>::quiet_NaN();
    q.y = ok ? static_cast<float>(s.points.uv(2 * i + 1)) : std::numeric_limits<float>::quiet_NaN();
    poly.polygon.points.push_back(q);
  }
  l.points.publish(poly);
  if (state_changed) {
    std_msgs::String st;
    st.data = s.state;
    l.state.publish(st);
  }
  if (!markers.empty() && l.markers) {
    std_msgs::Header h;
    h.stamp = poly.header.stamp;
    h.frame_id = settings().markers.frame_id;
    visualization_msgs::MarkerArray array;
    array.markers.resize(markers.size());
    for (std::size_t i = 0; i < markers.size(); ++i) fill(array.markers[i], markers[i], h);
    l.markers.publish(array);
  }
  if (s.has_overlay && settings().overlay) {
    std_msgs::Header h;
    h.stamp = poly.header.stamp;
    h.frame_id = "softservo_overlay";
    l.overlay.publish(cv_bridge::CvImage(h, "bgr8", s.overlay).toImageMsg());
  }
}

}  // namespace softservo::ros
