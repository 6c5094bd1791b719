#include "ros2_velocity.hpp"

#include "dds_endpoint.hpp"
#include "geometry_msgs.h"
#include "ros2_settings.hpp"
#include "sensor_msgs.h"
#include "std_msgs.h"
#include "wall_clock.hpp"

#include <string_view>

namespace softservo::ros2 {

namespace {

struct VelocitySettings {
  ros_common::VelocitySettings common;
  std::string qos;
  static const SettingsSpec<VelocitySettings>& spec() {
    using S = VelocitySettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.include(&S::common, ros_common::VelocitySettings::spec());
      declare_qos(s, &S::qos, "default", "state");
      return s;
    }();
    return spec;
  }
};

}  // namespace

class Ros2VelocityRobot::Link final : public ros_common::VelocityCore::Link {
 public:
  Link(const ros_common::VelocitySettings& s, const std::string& qos, ros_common::VelocityCore& core)
      : frame_id_(s.frame_id),
        pub_(s.command_type == "twist" ? &geometry_msgs_msg_dds__TwistStamped__desc
                                       : &std_msgs_msg_dds__Float64MultiArray__desc,
             s.command_topic, Qos::Default, "ros2.velocity") {
    Subscription::Callback on_state;
    const dds_topic_descriptor_t* type = nullptr;
    if (s.state_type == "pose") {
      type = &geometry_msgs_msg_dds__PoseStamped__desc;
      on_state = [&core](const void* sample, const dds_sample_info_t&) {
        const auto& m = *static_cast<const geometry_msgs_msg_dds__PoseStamped_*>(sample);
        const auto& p = m.pose.position;
        const auto& q = m.pose.orientation;
        const double position[3] = {p.x, p.y, p.z}, orientation[4] = {q.x, q.y, q.z, q.w};
        core.deliver_pose(position, orientation, {m.header.stamp.sec, m.header.stamp.nanosec});
      };
    } else {
      type = &sensor_msgs_msg_dds__JointState__desc;
      on_state = [&core](const void* sample, const dds_sample_info_t&) {
        const auto& m = *static_cast<const sensor_msgs_msg_dds__JointState_*>(sample);
        core.deliver_joints(m.name._length,
                            [&](std::size_t k) { return std::string_view(m.name._buffer[k] ? m.name._buffer[k] : ""); },
                            m.position._buffer, m.position._length, m.velocity._length, m.effort._length,
                            {m.header.stamp.sec, m.header.stamp.nanosec});
      };
    }
    sub_ = std::make_unique<Subscription>(type, s.state_topic, qos_named(qos), std::move(on_state), "ros2.velocity");
  }
  void send_twist(const double c[6]) override {
    geometry_msgs_msg_dds__TwistStamped_ m{};
    set_stamp(m.header.stamp, ros_common::wall_now());
    m.header.frame_id = const_cast<char*>(frame_id_.c_str());
    m.twist.linear = {c[0], c[1], c[2]};
    m.twist.angular = {c[3], c[4], c[5]};
    pub_.write(&m);
  }
  void send_array(const std::vector<double>& data) override {
    std_msgs_msg_dds__Float64MultiArray_ m{};  // layout: no dims, as a ros2_control command
    view(m.data, const_cast<double*>(data.data()), data.size());
    pub_.write(&m);
  }
  bool has_subscriber() override { return pub_.subscribers() > 0; }
  void flush() override { pub_.wait_for_acks(0.2); }

 private:
  std::string frame_id_;
  Publication pub_;
  std::unique_ptr<Subscription> sub_;
};

std::vector<ParamSpec> Ros2VelocityRobot::params() { return VelocitySettings::spec().params(); }

Ros2VelocityRobot::Ros2VelocityRobot(const Context& ctx)
    : CoreVelocityRobot(ctx.params.as<VelocitySettings>().common, ctx.period),
      qos_(ctx.params.as<VelocitySettings>().qos) {
  check_topic("command_topic", core().settings().command_topic);
  check_topic("state_topic", core().settings().state_topic);
}

Ros2VelocityRobot::~Ros2VelocityRobot() {
  core().shutdown();  // zero published, publisher thread gone: then the link goes
}

void Ros2VelocityRobot::start() {
  link_ = std::make_unique<Link>(core().settings(), qos_, core());
  core().start(*link_, "ros2.velocity");
}

}  // namespace softservo::ros2
