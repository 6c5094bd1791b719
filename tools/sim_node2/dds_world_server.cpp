#include "dds_world_server.hpp"

#include "dds_endpoint.hpp"
#include "geometry_msgs.h"
#include "image_encoding.hpp"
#include "sensor_msgs.h"
#include "std_msgs.h"

#include "util/messages.hpp"

#include <softservo/error.hpp>

#include <cmath>
#include <iostream>
#include <limits>

namespace softservo::sim_node {

namespace {

using namespace softservo::ros2;
const char* const kWho = "softservo-sim-node2";

class DdsPorts final : public WorldPorts {
 public:
  DdsPorts(const ServerOptions& opt, std::vector<std::unique_ptr<RobotPort>>& robots, bool camera, bool track) {
    for (auto& r : robots) {
      const std::string base = opt.ns + "/robots" + std::to_string(r->index);
      auto ro = std::make_unique<Robot>();
      ro->state =
          std::make_unique<Publication>(&sensor_msgs_msg_dds__JointState__desc, base + "/state", Qos::Default, kWho);
      if (r->cartesian)
        ro->pose = std::make_unique<Publication>(&geometry_msgs_msg_dds__PoseStamped__desc, base + "/pose",
                                                 Qos::Default, kWho);
      RobotPort* port = r.get();
      ro->twist = std::make_unique<Subscription>(
          &geometry_msgs_msg_dds__TwistStamped__desc, base + "/cmd_twist", Qos::Default,
          [port](const void* sample, const dds_sample_info_t&) {
            const auto& t = static_cast<const geometry_msgs_msg_dds__TwistStamped_*>(sample)->twist;
            const double all[6] = {t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z};
            port->take_twist(all);
          },
          kWho);
      ro->array = std::make_unique<Subscription>(
          &std_msgs_msg_dds__Float64MultiArray__desc, base + "/command", Qos::Default,
          [port](const void* sample, const dds_sample_info_t&) {
            const auto& d = static_cast<const std_msgs_msg_dds__Float64MultiArray_*>(sample)->data;
            port->take(d._buffer, static_cast<int>(d._length));
          },
          kWho);
      ro->names.reserve(r->names.size());
      for (const auto& n : r->names) ro->names.push_back(const_cast<char*>(n.c_str()));
      robots_.push_back(std::move(ro));
    }
    if (camera)
      image_ = std::make_unique<Publication>(&sensor_msgs_msg_dds__Image__desc, opt.ns + "/camera/image",
                                             Qos::SensorData, kWho);
    if (track)
      points_ = std::make_unique<Publication>(&geometry_msgs_msg_dds__PolygonStamped__desc, opt.ns + "/points",
                                              Qos::Default, kWho);
  }

  void publish_frame(const Frame& frame, double stamp) override {
    const cv::Mat& img = frame.image;
    if (!img.isContinuous()) img.copyTo(continuous_);
    const cv::Mat& src = img.isContinuous() ? img : continuous_;
    sensor_msgs_msg_dds__Image_ m{};
    set_stamp(m.header.stamp, stamp);
    m.header.frame_id = camera_frame_;
    m.height = static_cast<std::uint32_t>(src.rows), m.width = static_cast<std::uint32_t>(src.cols);
    m.encoding = const_cast<char*>(ros_common::encoding_of(src));
    m.step = static_cast<std::uint32_t>(src.step[0]);
    view(m.data, const_cast<std::uint8_t*>(src.data), src.total() * src.elemSize());
    image_->write(&m);
  }
  void publish_points(const PointSet& s, double stamp) override {
    polygon_.resize(static_cast<std::size_t>(s.size()));
    for (int j = 0; j < s.size(); ++j) {
      const bool ok = s.valid[static_cast<std::size_t>(j)] != 0;
      auto& q = polygon_[static_cast<std::size_t>(j)];
      q.x = ok ? static_cast<float>(s.uv(2 * j)) : std::numeric_limits<float>::quiet_NaN();
      q.y = ok ? static_cast<float>(s.uv(2 * j + 1)) : std::numeric_limits<float>::quiet_NaN();
      q.z = 0.0f;
    }
    geometry_msgs_msg_dds__PolygonStamped_ m{};
    set_stamp(m.header.stamp, stamp);
    m.header.frame_id = camera_frame_;
    view(m.polygon.points, polygon_.data(), polygon_.size());
    points_->write(&m);
  }
  void publish_state(RobotPort& r, double stamp) override {
    Robot& ro = *robots_[static_cast<std::size_t>(r.index)];
    sensor_msgs_msg_dds__JointState_ js{};
    set_stamp(js.header.stamp, stamp);
    js.header.frame_id = empty_;
    view(js.name, ro.names.data(), ro.names.size());
    view(js.position, r.x.data(), static_cast<std::size_t>(r.x.size()));
    view(js.velocity, r.applied.data(), static_cast<std::size_t>(r.applied.size()));
    ro.state->write(&js);
    if (!r.cartesian) return;
    geometry_msgs_msg_dds__PoseStamped_ pose{};
    pose.header.stamp = js.header.stamp;
    pose.header.frame_id = world_frame_;
    pose.pose.orientation.w = 1.0;
    double* xyz[3] = {&pose.pose.position.x, &pose.pose.position.y, &pose.pose.position.z};
    for (int i = 0; i < r.x.size(); ++i) *xyz[r.linear[static_cast<std::size_t>(i)]] = r.x(i);
    ro.pose->write(&pose);
  }

 private:
  struct Robot {
    std::unique_ptr<Publication> state, pose;
    std::unique_ptr<Subscription> twist, array;
    std::vector<char*> names;  // into the port's names
  };
  std::vector<std::unique_ptr<Robot>> robots_;  // by RobotPort::index
  std::unique_ptr<Publication> image_, points_;
  std::vector<geometry_msgs_msg_dds__Point32_> polygon_;
  cv::Mat continuous_;
  char camera_frame_[7] = "camera";
  char world_frame_[6] = "world";
  char empty_[1] = "";
};

}  // namespace

int serve_dds(host::Pipeline& p, const ServerOptions& opt, const std::atomic<bool>& quit) {
  std::vector<std::unique_ptr<RobotPort>> robots;
  std::unique_ptr<DdsPorts> ports;
  const bool track = opt.track && p.camera;
  try {
    participant(kWho);
    robots = make_ports(p, opt);
    ports = std::make_unique<DdsPorts>(opt, robots, p.camera != nullptr, track);
  } catch (const std::exception& e) {
    const std::string what = e.what();  // the endpoints' errors name the program already
    host::print_error((what.rfind(kWho, 0) == 0 ? "" : std::string(kWho) + ": ") + what);
    return 2;
  }
  std::cout << kWho << ": serving " << robots.size() << " robot(s)" << (p.camera ? " and a camera" : "")
            << (track ? " and its tracked points" : "") << " on " << opt.ns << " (ROS 2 over DDS, domain "
            << participant_domain() << ")" << std::endl;
  const int rc = run_world(p, opt, robots, *ports, quit, kWho);
  ports.reset();  // the subscriptions go before the ports they write to
  return rc;
}

}  // namespace softservo::sim_node
