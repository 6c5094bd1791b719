#include "ros2_telemetry.hpp"

#include "dds_endpoint.hpp"
#include "geometry_msgs.h"
#include "image_encoding.hpp"
#include "ros2_settings.hpp"
#include "sensor_msgs.h"
#include "std_msgs.h"
#include "visualization_msgs.h"
#include "wall_clock.hpp"

#include <softservo/error.hpp>

#include <limits>

namespace softservo::ros2 {

namespace {

struct TelemetrySettings {
  ros_common::TelemetrySettings common;
  static const SettingsSpec<TelemetrySettings>& spec() {
    using S = TelemetrySettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.include(&S::common, ros_common::TelemetrySettings::spec());
      return s;
    }();
    return spec;
  }
};

// A Float64MultiArray over the publisher thread's buffers: one dimension
// for a vector, rows and cols for a matrix (std_msgs/MultiArrayLayout:
// stride of dim 0 = rows × cols).
struct ArrayMessage {
  std_msgs_msg_dds__Float64MultiArray_ msg{};
  std_msgs_msg_dds__MultiArrayDimension_ dims[2]{};
  std::vector<double> data;

  void set(const Vector& v, const char* label) {
    dims[0].label = const_cast<char*>(label);
    dims[0].size = dims[0].stride = static_cast<std::uint32_t>(v.size());
    view(msg.layout.dim, dims, 1);
    data.assign(v.data(), v.data() + v.size());
    view(msg.data, data.data(), data.size());
  }
  void set(const Matrix& a) {
    const auto rows = static_cast<std::uint32_t>(a.rows()), cols = static_cast<std::uint32_t>(a.cols());
    dims[0].label = const_cast<char*>("rows"), dims[0].size = rows, dims[0].stride = rows * cols;
    dims[1].label = const_cast<char*>("cols"), dims[1].size = cols, dims[1].stride = cols;
    view(msg.layout.dim, dims, 2);
    data.resize(static_cast<std::size_t>(rows) * cols);
    for (std::uint32_t i = 0; i < rows; ++i)
      for (std::uint32_t j = 0; j < cols; ++j) data[i * cols + j] = a(i, j);
    view(msg.data, data.data(), data.size());
  }
};

}  // namespace

struct Ros2Telemetry::Link {
  std::unique_ptr<Publication> eta, error, target, u, x, p, A, H, t, points, state, markers, overlay;
  ArrayMessage array;
  std::vector<geometry_msgs_msg_dds__Point32_> polygon;
  std::vector<visualization_msgs_msg_dds__Marker_> marker_msgs;
  std::vector<std::vector<geometry_msgs_msg_dds__Point_>> marker_points;
  std::string frame_id;
};

std::vector<ParamSpec> Ros2Telemetry::params() { return TelemetrySettings::spec().params(); }

Ros2Telemetry::Ros2Telemetry(const Context& ctx) : TelemetryCore(ctx.params.as<TelemetrySettings>().common) {
  check_topic("ns", settings().ns + "/state");
}

Ros2Telemetry::~Ros2Telemetry() { stop_thread(); }  // then the publications go with link_

void Ros2Telemetry::connect() {
  auto l = std::make_unique<Link>();
  const char* who = "ros2.telemetry";
  auto array = [&](const char* name) {
    return std::make_unique<Publication>(&std_msgs_msg_dds__Float64MultiArray__desc, topic(name), Qos::Default, who);
  };
  l->eta = array("eta"), l->error = array("err"), l->target = array("target");
  l->u = array("u"), l->x = array("x"), l->p = array("p"), l->A = array("A");
  l->H = std::make_unique<Publication>(&std_msgs_msg_dds__Float64__desc, topic("H"), Qos::Default, who);
  l->t = std::make_unique<Publication>(&std_msgs_msg_dds__Float64__desc, topic("t"), Qos::Default, who);
  l->points =
      std::make_unique<Publication>(&geometry_msgs_msg_dds__PolygonStamped__desc, topic("points"), Qos::Default, who);
  l->state = std::make_unique<Publication>(&std_msgs_msg_dds__String__desc, topic("state"), Qos::Latched, who);
  if (settings().markers.enabled)
    l->markers = std::make_unique<Publication>(&visualization_msgs_msg_dds__MarkerArray__desc, topic("markers"),
                                               Qos::Default, who);
  if (settings().overlay)
    l->overlay =
        std::make_unique<Publication>(&sensor_msgs_msg_dds__Image__desc, topic("overlay"), Qos::SensorData, who);
  l->frame_id = settings().markers.frame_id;
  link_ = std::move(l);
}

bool Ros2Telemetry::state_subscribed() { return link_ && link_->state->subscribers() > 0; }

void Ros2Telemetry::publish(const ros_common::TelemetrySample& s, bool state_changed,
                            const std::vector<ros_common::Marker>& markers) {
  auto& l = *link_;
  auto send = [&](Publication& pub, const auto& v, const char* label) {
    l.array.set(v, label);
    pub.write(&l.array.msg);
  };
  send(*l.eta, s.eta, "eta"), send(*l.error, s.error, "err"), send(*l.target, s.target, "target");
  send(*l.u, s.u, "u"), send(*l.x, s.x, "x"), send(*l.p, s.p, "p");
  l.array.set(s.jacobian), l.A->write(&l.array.msg);
  std_msgs_msg_dds__Float64_ f{};
  f.data = s.energy, l.H->write(&f);
  f.data = s.t, l.t->write(&f);

  const double now = ros_common::wall_now();
  geometry_msgs_msg_dds__PolygonStamped_ poly{};
  set_stamp(poly.header.stamp, now);
  poly.header.frame_id = const_cast<char*>(l.frame_id.c_str());
  l.polygon.resize(static_cast<std::size_t>(s.points.size()));
  for (int i = 0; i < s.points.size(); ++i) {
    const bool ok = s.points.valid[static_cast<std::size_t>(i)] != 0;
    auto& q = l.polygon[static_cast<std::size_t>(i)];
    q.x = ok ? static_cast<float>(s.points.uv(2 * i)) : std::numeric_limits<float>::quiet_NaN();
    q.y = ok ? static_cast<float>(s.points.uv(2 * i + 1)) : std::numeric_limits<float>::quiet_NaN();
    q.z = 0.0f;
  }
  view(poly.polygon.points, l.polygon.data(), l.polygon.size());
  l.points->write(&poly);

  if (state_changed) {
    std_msgs_msg_dds__String_ st{};
    st.data = const_cast<char*>(s.state.c_str());
    l.state->write(&st);
  }
  if (l.markers && !markers.empty()) {
    l.marker_msgs.assign(markers.size(), visualization_msgs_msg_dds__Marker_{});
    l.marker_points.resize(markers.size());
    static char empty[] = "";
    for (std::size_t i = 0; i < markers.size(); ++i) {
      const auto& m = markers[i];
      auto& out = l.marker_msgs[i];
      set_stamp(out.header.stamp, now);
      out.header.frame_id = const_cast<char*>(l.frame_id.c_str());
      out.ns = const_cast<char*>(m.ns);
      out.id = m.id, out.type = m.type, out.action = m.action;
      out.pose.orientation.w = 1.0;
      out.scale = {m.scale, m.scale, m.scale};
      out.color = {m.rgba[0], m.rgba[1], m.rgba[2], m.rgba[3]};
      out.text = const_cast<char*>(m.text.c_str());
      out.texture_resource = out.mesh_resource = out.texture.header.frame_id = out.texture.format =
          out.mesh_file.filename = empty;
      auto& pts = l.marker_points[i];
      pts.clear();
      if (m.type == ros_common::Marker::Text) {
        if (m.xyz.size() >= 3) out.pose.position = {m.xyz[0], m.xyz[1], m.xyz[2]};
      } else {
        for (std::size_t k = 0; k + 2 < m.xyz.size(); k += 3) pts.push_back({m.xyz[k], m.xyz[k + 1], m.xyz[k + 2]});
      }
      view(out.points, pts.data(), pts.size());
    }
    visualization_msgs_msg_dds__MarkerArray_ array{};
    view(array.markers, l.marker_msgs.data(), l.marker_msgs.size());
    l.markers->write(&array);
  }
  if (l.overlay && s.has_overlay && !s.overlay.empty() && s.overlay.isContinuous()) {
    sensor_msgs_msg_dds__Image_ img{};
    set_stamp(img.header.stamp, now);
    static char overlay_frame[] = "softservo_overlay";
    img.header.frame_id = overlay_frame;
    img.height = static_cast<std::uint32_t>(s.overlay.rows), img.width = static_cast<std::uint32_t>(s.overlay.cols);
    img.encoding = const_cast<char*>(ros_common::encoding_of(s.overlay));
    img.step = static_cast<std::uint32_t>(s.overlay.step[0]);
    view(img.data, const_cast<std::uint8_t*>(s.overlay.data), s.overlay.total() * s.overlay.elemSize());
    l.overlay->write(&img);
  }
}

}  // namespace softservo::ros2
