#include "ros_velocity.hpp"

#include "ros_node.hpp"

#include <softservo/settings.hpp>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>

#include <thread>

namespace softservo::ros {

namespace {

struct VelocitySettings {
  ros_common::VelocitySettings common;
  double master_timeout;
  static const SettingsSpec<VelocitySettings>& spec() {
    using S = VelocitySettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.include(&S::common, ros_common::VelocitySettings::spec());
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

class RosVelocityRobot::Link final : public ros_common::VelocityCore::Link {
 public:
  explicit Link(const ros_common::VelocitySettings& s) : frame_id_(s.frame_id) {}
  void send_twist(const double c[6]) override {
    twist_.header.stamp = ::ros::Time::now();
    twist_.header.frame_id = frame_id_;
    twist_.twist.linear.x = c[0], twist_.twist.linear.y = c[1], twist_.twist.linear.z = c[2];
    twist_.twist.angular.x = c[3], twist_.twist.angular.y = c[4], twist_.twist.angular.z = c[5];
    pub.publish(twist_);
  }
  void send_array(const std::vector<double>& data) override {
    array_.data = data;
    pub.publish(array_);
  }
  bool has_subscriber() override { return pub.getNumSubscribers() > 0; }
  // roscpp writes to each subscriber's socket from its own thread: give the
  // zero a moment to leave the process.
  void flush() override {
    if (pub.getNumSubscribers() > 0) std::this_thread::sleep_for(std::chrono::milliseconds(30));
  }

  std::unique_ptr<::ros::NodeHandle> nh;
  ::ros::Publisher pub;
  ::ros::Subscriber sub;

 private:
  std::string frame_id_;
  geometry_msgs::TwistStamped twist_;
  std_msgs::Float64MultiArray array_;
};

std::vector<ParamSpec> RosVelocityRobot::params() { return VelocitySettings::spec().params(); }

RosVelocityRobot::RosVelocityRobot(const Context& ctx)
    : CoreVelocityRobot(ctx.params.as<VelocitySettings>().common, ctx.period),
      master_timeout_(ctx.params.as<VelocitySettings>().master_timeout) {}

RosVelocityRobot::~RosVelocityRobot() {
  core().shutdown();  // zero published, publisher thread gone: the link is no longer used
  if (link_) link_->sub.shutdown();
}

void RosVelocityRobot::start() {
  ensure_node(master_timeout_, "ros.velocity");
  const auto& s = core().settings();
  link_ = std::make_unique<Link>(s);
  link_->nh = std::make_unique<::ros::NodeHandle>();
  if (s.command_type == "twist")
    link_->pub = link_->nh->advertise<geometry_msgs::TwistStamped>(s.command_topic, 4);
  else
    link_->pub = link_->nh->advertise<std_msgs::Float64MultiArray>(s.command_topic, 4);
  if (s.state_type == "pose") {
    link_->sub = link_->nh->subscribe<geometry_msgs::PoseStamped>(
        s.state_topic, 4,
        [this](const geometry_msgs::PoseStamped::ConstPtr& m) {
          const auto& p = m->pose.position;
          const auto& q = m->pose.orientation;
          const double position[3] = {p.x, p.y, p.z}, orientation[4] = {q.x, q.y, q.z, q.w};
          core().deliver_pose(position, orientation, {m->header.stamp.sec, m->header.stamp.nsec});
        },
        ::ros::VoidConstPtr(), ::ros::TransportHints().tcpNoDelay());
  } else {
    link_->sub = link_->nh->subscribe<sensor_msgs::JointState>(
        s.state_topic, 4,
        [this](const sensor_msgs::JointState::ConstPtr& m) {
          core().deliver_joints(m->name.size(), [&](std::size_t k) -> const std::string& { return m->name[k]; },
                                m->position.data(), m->position.size(), m->velocity.size(), m->effort.size(),
                                {m->header.stamp.sec, m->header.stamp.nsec});
        },
        ::ros::VoidConstPtr(), ::ros::TransportHints().tcpNoDelay());
  }
  core().start(*link_, "ros.velocity");
}

}  // namespace softservo::ros
