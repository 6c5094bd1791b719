#include "world_server.hpp"

#include "util/messages.hpp"

#include <cv_bridge/cv_bridge.h>
#include <geometry_msgs/PolygonStamped.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>

#include <cmath>
#include <iostream>

namespace softservo::sim_node {

namespace {

class RosPorts final : public WorldPorts {
 public:
  RosPorts(::ros::NodeHandle& nh, const ServerOptions& opt, std::vector<std::unique_ptr<RobotPort>>& robots,
           bool camera, bool track)
      : it_(nh) {
    for (auto& r : robots) {
      const std::string base = opt.ns + "/robots" + std::to_string(r->index);
      Robot& ro = robots_.emplace_back();
      ro.state = nh.advertise<sensor_msgs::JointState>(base + "/state", 8);
      if (r->cartesian) ro.pose = nh.advertise<geometry_msgs::PoseStamped>(base + "/pose", 8);
      RobotPort* port = r.get();
      ro.twist = nh.subscribe<geometry_msgs::TwistStamped>(
          base + "/cmd_twist", 8,
          [port](const geometry_msgs::TwistStamped::ConstPtr& m) {
            const double all[6] = {m->twist.linear.x,  m->twist.linear.y,  m->twist.linear.z,
                                   m->twist.angular.x, m->twist.angular.y, m->twist.angular.z};
            port->take_twist(all);
          },
          ::ros::VoidConstPtr(), ::ros::TransportHints().tcpNoDelay());
      ro.array = nh.subscribe<std_msgs::Float64MultiArray>(
          base + "/command", 8,
          [port](const std_msgs::Float64MultiArray::ConstPtr& m) {
            port->take(m->data.data(), static_cast<int>(m->data.size()));
          },
          ::ros::VoidConstPtr(), ::ros::TransportHints().tcpNoDelay());
    }
    if (camera) image_ = it_.advertise(opt.ns + "/camera/image", 2);
    if (track) points_ = nh.advertise<geometry_msgs::PolygonStamped>(opt.ns + "/points", 4);
  }

  void publish_frame(const Frame& frame, double stamp) override {
    header_.stamp = ::ros::Time(stamp);
    header_.frame_id = "camera";
    header_.seq = static_cast<std::uint32_t>(frame.index);
    image_.publish(
        cv_bridge::CvImage(header_, frame.image.channels() == 1 ? "mono8" : "bgr8", frame.image).toImageMsg());
  }
  void publish_points(const PointSet& s, double) override {
    geometry_msgs::PolygonStamped m;
    m.header = header_;  // the frame's
    for (int j = 0; j < s.size(); ++j) {
      geometry_msgs::Point32 q;
      const bool ok = s.valid[static_cast<std::size_t>(j)] != 0;
      q.x = ok ? static_cast<float>(s.uv(2 * j)) : std::nanf("");
      q.y = ok ? static_cast<float>(s.uv(2 * j + 1)) : std::nanf("");
      m.polygon.points.push_back(q);
    }
    points_.publish(m);
  }
  void publish_state(RobotPort& r, double stamp) override {
    Robot& ro = robots_[static_cast<std::size_t>(r.index)];
    sensor_msgs::JointState js;
    js.header.stamp = ::ros::Time(stamp);
    js.name = r.names;
    js.position.assign(r.x.data(), r.x.data() + r.x.size());
    js.velocity.assign(r.applied.data(), r.applied.data() + r.applied.size());
    ro.state.publish(js);
    if (!r.cartesian) return;
    geometry_msgs::PoseStamped pose;
    pose.header.stamp = js.header.stamp;
    pose.header.frame_id = "world";
    pose.pose.orientation.w = 1.0;
    double* xyz[3] = {&pose.pose.position.x, &pose.pose.position.y, &pose.pose.position.z};
    for (int i = 0; i < r.x.size(); ++i) *xyz[r.linear[static_cast<std::size_t>(i)]] = r.x(i);
    ro.pose.publish(pose);
  }
  bool ok() override { return ::ros::ok(); }

 private:
  struct Robot {
    ::ros::Subscriber twist, array;
    ::ros::Publisher state, pose;
  };
  std::vector<Robot> robots_;  // by RobotPort::index
  image_transport::ImageTransport it_;
  image_transport::Publisher image_;
  ::ros::Publisher points_;
  std_msgs::Header header_;
};

}  // namespace

int serve_ros1(host::Pipeline& p, const ServerOptions& opt, const std::atomic<bool>& quit, int argc, char** argv) {
  ::ros::init(argc, argv, "softservo_sim", ::ros::init_options::NoSigintHandler);
  if (!::ros::master::check()) {
    host::print_error("softservo-sim-node: no ROS master at " + ::ros::master::getURI() +
                      " (start roscore, or set ROS_MASTER_URI)");
    return 2;
  }
  ::ros::NodeHandle nh;
  ::ros::AsyncSpinner spinner(1);
  spinner.start();
  int rc = 2;
  {
    std::vector<std::unique_ptr<RobotPort>> robots;
    try {
      robots = make_ports(p, opt);
    } catch (const std::exception& e) {
      host::print_error(std::string("softservo-sim-node: ") + e.what());
      return 2;
    }
    const bool track = opt.track && p.camera;
    RosPorts ports(nh, opt, robots, p.camera != nullptr, track);
    std::cout << "softservo-sim-node: serving " << robots.size() << " robot(s)" << (p.camera ? " and a camera" : "")
              << (track ? " and its tracked points" : "") << " on " << opt.ns << " (master " << ::ros::master::getURI()
              << ")" << std::endl;
    rc = run_world(p, opt, robots, ports, quit, "softservo-sim-node");
  }
  spinner.stop();
  ::ros::shutdown();
  return rc;
}

}  // namespace softservo::sim_node
