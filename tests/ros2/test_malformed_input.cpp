// Malformed ROS 2 input, published by this test over DDS (a test domain on
// loopback) to ros2.camera, ros2.points and ros2.velocity: each message that
// breaks a rule of plugins/ros_common/input_rules.hpp is refused with a fault
// naming the rule, and the last command on the command topic is zero.
// ros2.camera and ros2.points run in the host (`softservo run`, a child
// process): the run stops with that fault in summary.json. ros2.velocity's
// malformed states are checked in this process (command() is the host's
// robot call: its fault is the stop reason's text) and once through the host.
#include "../ros/malformed_input.hpp"
#include "dds_peers.hpp"
#include "geometry_msgs.h"
#include "image_encoding.hpp"
#include "ros2_velocity.hpp"
#include "sensor_msgs.h"
#include "std_msgs.h"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

using namespace softservo;
using namespace softservo::ros2test;
using softservo::ros2::Publication;
using softservo::ros2::Qos;
namespace fs = std::filesystem;
namespace rt = softservo::rostest;

namespace {

const std::string kHost = std::string(SOFTSERVO_BINARY_DIR) + "/bin/softservo";

double wall() { return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count(); }

std::vector<double> twist_of(const void* s) {
  const auto& t = static_cast<const geometry_msgs_msg_dds__TwistStamped_*>(s)->twist;
  return {t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z};
}

// An image message over memory the caller keeps.
struct ImageSpec {
  std::uint32_t width = 64, height = 48, step = 64;
  std::string encoding = "mono8";
  std::size_t bytes = 64 * 48;
  double stamp_offset = 0.0;  // s from now
};

void publish_image(Publication& pub, const ImageSpec& spec) {
  static std::vector<std::uint8_t> pixels(64 * 48 * 4, 90);
  sensor_msgs_msg_dds__Image_ m{};
  softservo::ros2::set_stamp(m.header.stamp, wall() + spec.stamp_offset);
  char frame[] = "camera";
  m.header.frame_id = frame;
  std::string encoding = spec.encoding;
  m.width = spec.width, m.height = spec.height, m.step = spec.step;
  m.encoding = encoding.data();
  softservo::ros2::view(m.data, pixels.data(), std::min(spec.bytes, pixels.size()));
  pub.write(&m);
}

void publish_points(Publication& pub, std::vector<geometry_msgs_msg_dds__Point32_> p, double stamp_offset) {
  geometry_msgs_msg_dds__PolygonStamped_ m{};
  softservo::ros2::set_stamp(m.header.stamp, wall() + stamp_offset);
  char empty[] = "";
  m.header.frame_id = empty;
  softservo::ros2::view(m.polygon.points, p.data(), p.size());
  pub.write(&m);
}

struct PoseSpec {
  double position[3] = {0.0, 0.0, 0.0};
  double orientation[4] = {0, 0, 0, 1};
  double stamp_offset = 0.0;
};

void publish_pose(Publication& pub, const PoseSpec& spec) {
  geometry_msgs_msg_dds__PoseStamped_ m{};
  softservo::ros2::set_stamp(m.header.stamp, wall() + spec.stamp_offset);
  char frame[] = "base";
  m.header.frame_id = frame;
  m.pose.position = {spec.position[0], spec.position[1], spec.position[2]};
  m.pose.orientation = {spec.orientation[0], spec.orientation[1], spec.orientation[2], spec.orientation[3]};
  pub.write(&m);
}

// The host, its robot on the test's topics, and what it commanded.
struct HostRun {
  std::string dir;
  Publication pose{&geometry_msgs_msg_dds__PoseStamped__desc, rt::kMalformedPose, Qos::Default, "test"};
  Recorder<std::vector<double>> cmds{&geometry_msgs_msg_dds__TwistStamped__desc, rt::kMalformedCommands, Qos::Default,
                                     twist_of};
  std::atomic<bool> pose_ok{true};
  Repeater state{100.0, [this] {
                   if (pose_ok) publish_pose(pose, {});
                 }};
  std::unique_ptr<rostest::ChildProcess> host;

  HostRun(const std::string& name, bool camera) : dir(domain().dir() + "/malformed/" + name) {
    fs::create_directories(dir);
    std::ofstream(dir + "/pipeline.toml") << rt::malformed_input_pipeline("ros2", camera);
    host = std::make_unique<rostest::ChildProcess>(
        std::vector<std::string>{kHost, "run", dir + "/pipeline.toml", "--clock", "wall", "--out", dir + "/run",
                                 "--force"},
        dir + "/host.log");
  }
  // Until the robot has been commanded to move (the run is under way).
  bool moving() {
    return cmds.wait_for(20.0, [](const auto& s) {
      int moving = 0;
      for (const auto& c : s) moving += all_zero(c.v) ? 0 : 1;
      return moving >= 5;
    });
  }
  // The run stopped on a fault: stop_reason starts with `prefix` and holds
  // `part`, which `suffix` follows; zero is the last command.
  void check_fault(const std::string& prefix, const std::string& part, const std::string& suffix) {
    const int rc = host->wait(20.0);
    INFO(host->log());
    CHECK(rc == 1);
    const std::string text = read_text(dir + "/run/summary.json");
    REQUIRE_FALSE(text.empty());
    const auto summary = nlohmann::json::parse(text);
    const std::string reason = summary["stop_reason"];
    MESSAGE(reason);
    CHECK(reason.rfind(prefix, 0) == 0);
    const auto at = reason.find(part);
    CHECK(at != std::string::npos);
    CHECK(reason.find(suffix, at) != std::string::npos);
    CHECK(summary["robots_stopped"] == true);
    CHECK(cmds.wait_for(2.0, [](const auto& s) { return !s.empty() && all_zero(s.back().v); }));
  }
};

void ready() { REQUIRE(domain().id() >= 100); }

}  // namespace

TEST_CASE("ros2.camera in the host: each malformed image stops the run on a fault naming it, zero velocity last") {
  ready();
  struct Case {
    const char* name;
    ImageSpec image;
    const char* reason;
  };
  const std::uint32_t cap = ros_common::kMaxImageSide;
  const Case cases[] = {
      {"encoding", {64, 48, 256, "32FC1", 64 * 48 * 4, 0.0}, "unsupported encoding '32FC1'"},
      {"step-vs-data", {64, 48, 80, "mono8", 64 * 48, 0.0}, "step x height is 3840 bytes"},
      {"data-vs-size", {64, 48, 64, "mono8", 64 * 40, 0.0}, "step x height is 3072 bytes"},
      {"short-step", {64, 48, 32, "mono8", 32 * 48, 0.0}, "step shorter than a row"},
      {"too-wide", {cap + 1, 1, cap + 1, "mono8", 64, 0.0}, "larger than 16384 px a side"},
      {"too-large", {cap, cap, 4 * cap, "bgra8", 64, 0.0}, "more than 256 MiB"},
      {"other-size", {32, 24, 32, "mono8", 32 * 24, 0.0}, "image 32x24, the stream started at 64x48"},
      {"future", {64, 48, 64, "mono8", 64 * 48, 5.0}, "in the future (max_stamp_lead 0.1 s)"},
      {"old", {64, 48, 64, "mono8", 64 * 48, -5.0}, "s old (max_stamp_age 1 s)"},
  };
  Publication camera(&sensor_msgs_msg_dds__Image__desc, rt::kMalformedCamera, Qos::SensorData, "test");
  for (const Case& c : cases) {
    const std::string name = c.name;
    CAPTURE(name);
    std::atomic<bool> good{true};
    Repeater frames(30.0, [&] {
      if (good) publish_image(camera, {});
    });
    HostRun run(std::string("camera-") + c.name, true);
    REQUIRE(run.moving());
    good = false;
    for (int i = 0; i < 3; ++i) {  // best effort: more than once
      publish_image(camera, c.image);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    run.check_fault("fault: camera input refused: ", c.reason, " on /m/camera");
  }
}

TEST_CASE("ros2.points in the host: each malformed message stops the run on a fault naming it, zero velocity last") {
  ready();
  using P = geometry_msgs_msg_dds__Point32_;
  const std::vector<P> good_points{{300, 200, 0}, {310, 210, 0}, {320, 220, 0}};
  const float inf = std::numeric_limits<float>::infinity();
  struct Case {
    const char* name;
    std::vector<P> points;
    double stamp_offset;
    const char* reason;
  };
  const Case cases[] = {
      {"count", {{300, 200, 0}, {310, 210, 0}}, 0.0, "2 points, 3 expected"},
      {"infinite", {{300, 200, 0}, {inf, 210, 0}, {320, 220, 0}}, 0.0, "point 1 has an infinite u"},
      {"future", good_points, 5.0, "in the future"},
      {"old", good_points, -5.0, "s old"},
  };
  Publication points(&geometry_msgs_msg_dds__PolygonStamped__desc, rt::kMalformedPoints, Qos::Default, "test");
  for (const Case& c : cases) {
    const std::string name = c.name;
    CAPTURE(name);
    std::atomic<bool> good{true};
    Repeater perception(50.0, [&] {
      if (good) publish_points(points, good_points, 0.0);
    });
    HostRun run(std::string("points-") + c.name, false);
    REQUIRE(run.moving());
    good = false;
    std::this_thread::sleep_for(std::chrono::milliseconds(40));  // the repeater's last good one is out
    publish_points(points, c.points, c.stamp_offset);
    run.check_fault("fault: tracker input refused: ", c.reason, " on /m/points");
  }
}

TEST_CASE("ros2.velocity in the host: a malformed state stops the run on the robot's fault, zero velocity last") {
  ready();
  Publication points(&geometry_msgs_msg_dds__PolygonStamped__desc, rt::kMalformedPoints, Qos::Default, "test");
  const std::vector<geometry_msgs_msg_dds__Point32_> good_points{{300, 200, 0}, {310, 210, 0}, {320, 220, 0}};
  Repeater perception(50.0, [&] { publish_points(points, good_points, 0.0); });
  HostRun run("velocity-nan", false);
  REQUIRE(run.moving());
  run.pose_ok = false;
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  PoseSpec bad;
  bad.position[1] = std::nan("");
  publish_pose(run.pose, bad);
  run.check_fault("fault: robots[0] refused the command: state refused: ", "PoseStamped with a non-finite position",
                  " on /m/pose; zero velocity published");
}

TEST_CASE("ros2.velocity: each malformed state is refused by command() with the rule, zero velocity published") {
  ready();
  const auto context = [](Strings axes, const char* state_type) {
    Context c;
    for (const auto& s : softservo::ros2::Ros2VelocityRobot::params())
      if (s.default_value()) c.params.set(s.name(), *s.default_value());
    const bool joints = std::string(state_type) == "joint_state";
    c.params.set("command_topic", std::string(joints ? "/v/commands" : "/v/cmd_vel"));
    c.params.set("command_type", std::string(joints ? "float64_array" : "twist"));
    c.params.set("state_topic", std::string(joints ? "/v/joint_states" : "/v/pose"));
    c.params.set("state_type", std::string(state_type));
    c.params.set("axes", std::move(axes));
    c.params.set("stale_timeout", 2.0);
    c.period = 0.004;
    return c;
  };
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  {
    Publication pose(&geometry_msgs_msg_dds__PoseStamped__desc, "/v/pose", Qos::Default, "test");
    Recorder<std::vector<double>> cmds(&geometry_msgs_msg_dds__TwistStamped__desc, "/v/cmd_vel", Qos::Default,
                                       twist_of);
    struct Case {
      const char* name;
      PoseSpec pose;
      const char* reason;
    };
    const Case cases[] = {
        {"nan position", {{0, nan, 0}, {0, 0, 0, 1}, 0.0}, "PoseStamped with a non-finite position"},
        {"inf position", {{inf, 0, 0}, {0, 0, 0, 1}, 0.0}, "PoseStamped with a non-finite position"},
        {"nan orientation", {{0, 0, 0}, {nan, 0, 0, 1}, 0.0}, "PoseStamped with a non-finite orientation"},
        {"not a unit quaternion", {{0, 0, 0}, {0, 0, 0, 2}, 0.0}, "orientation of norm 2.0"},
        {"future", {{0, 0, 0}, {0, 0, 0, 1}, 5.0}, "in the future"},
        {"old", {{0, 0, 0}, {0, 0, 0, 1}, -5.0}, "s old"},
    };
    for (const Case& c : cases) {
      const std::string name = c.name;
      CAPTURE(name);
      std::atomic<bool> good{true};
      Repeater state(100.0, [&] {
        if (good) publish_pose(pose, {});
      });
      softservo::ros2::Ros2VelocityRobot robot(context({"x", "rz"}, "pose"));
      robot.start();
      Vector u(2);
      u << 0.1, 0.1;
      REQUIRE(robot.command(u, 0.004).is_ok());
      REQUIRE(cmds.wait_for(2.0, [](const auto& s) { return !s.empty() && !all_zero(s.back().v); }));
      good = false;
      std::this_thread::sleep_for(std::chrono::milliseconds(30));
      publish_pose(pose, c.pose);
      Status st;
      for (const double end = now_s() + 2.0; (st = robot.command(u, 0.004)).is_ok() && now_s() < end;)
        std::this_thread::sleep_for(std::chrono::milliseconds(4));
      INFO(st.message());
      CHECK_FALSE(st.is_ok());
      CHECK(st.message().find(std::string("state refused: ")) != std::string::npos);
      CHECK(st.message().find(c.reason) != std::string::npos);
      CHECK(st.message().find("on /v/pose; zero velocity published") != std::string::npos);
      CHECK(cmds.wait_for(1.0, [](const auto& s) { return !s.empty() && all_zero(s.back().v); }));
      CHECK(robot.stop().is_ok());
    }
  }
  Publication joints(&sensor_msgs_msg_dds__JointState__desc, "/v/joint_states", Qos::Default, "test");
  Recorder<std::vector<double>> cmds(
      &std_msgs_msg_dds__Float64MultiArray__desc, "/v/commands", Qos::Default, [](const void* s) {
        const auto& d = static_cast<const std_msgs_msg_dds__Float64MultiArray_*>(s)->data;
        return std::vector<double>(d._buffer, d._buffer + d._length);
      });
  struct JointCase {
    const char* name;
    std::size_t positions, velocities, efforts;
    double first_position, stamp_offset;
    const char* reason;
  };
  const JointCase cases[] = {
      {"positions", 1, 0, 0, 1.0, 0.0, "JointState with 2 names, 1 positions, 0 velocities, 0 efforts"},
      {"velocities", 2, 1, 0, 1.0, 0.0, "JointState with 2 names, 2 positions, 1 velocities, 0 efforts"},
      {"efforts", 2, 2, 3, 1.0, 0.0, "JointState with 2 names, 2 positions, 2 velocities, 3 efforts"},
      {"nan joint", 2, 0, 0, nan, 0.0, "joint shoulder at nan"},
      {"future", 2, 0, 0, 1.0, 5.0, "in the future"},
  };
  const auto publish_joints = [&](const JointCase* c) {
    char a[] = "shoulder", b[] = "elbow", empty[] = "";
    char* names[2] = {a, b};
    double q[3] = {c ? c->first_position : 1.0, 2.0, 3.0}, v[3] = {0, 0, 0}, e[3] = {0, 0, 0};
    sensor_msgs_msg_dds__JointState_ m{};
    softservo::ros2::set_stamp(m.header.stamp, wall() + (c ? c->stamp_offset : 0.0));
    m.header.frame_id = empty;
    softservo::ros2::view(m.name, names, 2);
    softservo::ros2::view(m.position, q, c ? c->positions : 2);
    softservo::ros2::view(m.velocity, v, c ? c->velocities : 0);
    softservo::ros2::view(m.effort, e, c ? c->efforts : 0);
    joints.write(&m);
  };
  for (const JointCase& c : cases) {
    const std::string name = c.name;
    CAPTURE(name);
    std::atomic<bool> good{true};
    Repeater state(100.0, [&] {
      if (good) publish_joints(nullptr);
    });
    softservo::ros2::Ros2VelocityRobot robot(context({"shoulder", "elbow"}, "joint_state"));
    robot.start();
    Vector u(2);
    u << 0.1, 0.1;
    REQUIRE(robot.command(u, 0.004).is_ok());
    REQUIRE(cmds.wait_for(2.0, [](const auto& s) { return !s.empty() && !all_zero(s.back().v); }));
    good = false;
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    publish_joints(&c);
    Status st;
    for (const double end = now_s() + 2.0; (st = robot.command(u, 0.004)).is_ok() && now_s() < end;)
      std::this_thread::sleep_for(std::chrono::milliseconds(4));
    INFO(st.message());
    CHECK_FALSE(st.is_ok());
    CHECK(st.message().find(std::string("state refused: ")) != std::string::npos);
    CHECK(st.message().find(c.reason) != std::string::npos);
    CHECK(cmds.wait_for(1.0, [](const auto& s) { return !s.empty() && all_zero(s.back().v); }));
    CHECK(robot.stop().is_ok());
  }
}
