// Malformed ROS 1 input, published by this test through a roscore of its own
// (127.0.0.1, a free port) to ros.camera, ros.points and ros.velocity: each
// message that breaks a rule of plugins/ros_common/input_rules.hpp is
// refused with a fault naming the rule, and the last command on the command
// topic is zero. ros.camera and ros.points run in the host (`softservo run`,
// a child process): the run stops with that fault in summary.json.
// ros.velocity's malformed states are checked in this process (command() is
// the host's robot call: its fault is the stop reason's text) and once
// through the host. The same cases as tests/ros2/test_malformed_input.cpp.
#include "image_encoding.hpp"
#include "malformed_input.hpp"
#include "ros_observer.hpp"
#include "ros_velocity.hpp"

#include <doctest/doctest.h>
#include <geometry_msgs/PolygonStamped.h>
#include <geometry_msgs/PoseStamped.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <nlohmann/json.hpp>

#include <array>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

using namespace softservo;
using namespace softservo::rostest;
namespace fs = std::filesystem;

namespace {

const std::string kHost = std::string(SOFTSERVO_BINARY_DIR) + "/bin/softservo";

// Calls f at `hz` from its own thread while `on`, until destroyed.
class Repeater {
 public:
  Repeater(double hz, std::function<void()> f)
      : thread_([this, hz, f = std::move(f)] {
          while (!quit_) {
            if (on) f();
            std::this_thread::sleep_for(std::chrono::duration<double>(1.0 / hz));
          }
        }) {}
  ~Repeater() {
    quit_ = true;
    thread_.join();
  }
  std::atomic<bool> on{true};

 private:
  std::atomic<bool> quit_{false};
  std::thread thread_;
};

bool ready() {
  if (!shared_core().ready()) {
    MESSAGE("roscore did not start: " << shared_core().log());
    return false;
  }
  softservo::ros::ensure_node(10.0, "test");
  return true;
}

// A header stamp `offset` s from now.
::ros::Time stamp_in(double offset) { return ::ros::Time::now() + ::ros::Duration(offset); }

struct ImageSpec {
  std::uint32_t width = 64, height = 48, step = 64;
  std::string encoding = "mono8";
  std::size_t bytes = 64 * 48;
  double stamp_offset = 0.0;
};

sensor_msgs::Image image(const ImageSpec& spec) {
  sensor_msgs::Image m;
  m.header.stamp = stamp_in(spec.stamp_offset);
  m.header.frame_id = "camera";
  m.width = spec.width, m.height = spec.height, m.step = spec.step;
  m.encoding = spec.encoding;
  m.data.assign(spec.bytes, 90);
  return m;
}

geometry_msgs::PolygonStamped polygon(const std::vector<std::array<float, 2>>& uv, double stamp_offset) {
  geometry_msgs::PolygonStamped m;
  m.header.stamp = stamp_in(stamp_offset);
  for (const auto& p : uv) {
    geometry_msgs::Point32 q;
    q.x = p[0], q.y = p[1];
    m.polygon.points.push_back(q);
  }
  return m;
}

struct PoseSpec {
  double position[3] = {0.0, 0.0, 0.0};
  double orientation[4] = {0, 0, 0, 1};
  double stamp_offset = 0.0;
};

geometry_msgs::PoseStamped pose(const PoseSpec& spec) {
  geometry_msgs::PoseStamped m;
  m.header.stamp = stamp_in(spec.stamp_offset);
  m.header.frame_id = "base";
  m.pose.position.x = spec.position[0], m.pose.position.y = spec.position[1], m.pose.position.z = spec.position[2];
  m.pose.orientation.x = spec.orientation[0], m.pose.orientation.y = spec.orientation[1];
  m.pose.orientation.z = spec.orientation[2], m.pose.orientation.w = spec.orientation[3];
  return m;
}

const std::vector<std::array<float, 2>> kGoodPoints{{300, 200}, {310, 210}, {320, 220}};

// The host, its robot on the test's topics, and what it commanded.
struct HostRun {
  std::string dir;
  ::ros::Publisher pose_pub;
  CommandRecorder cmds{kMalformedCommands, true};
  Repeater state;
  std::unique_ptr<rostest::ChildProcess> host;

  HostRun(const std::string& name, bool camera)
      : dir(shared_core().dir() + "/malformed/" + name),
        pose_pub(::ros::NodeHandle().advertise<geometry_msgs::PoseStamped>(kMalformedPose, 4)),
        state(100.0, [this] { pose_pub.publish(pose({})); }) {
    fs::create_directories(dir);
    std::ofstream(dir + "/pipeline.toml") << malformed_input_pipeline("ros", camera);
    host = std::make_unique<rostest::ChildProcess>(
        std::vector<std::string>{kHost, "run", dir + "/pipeline.toml", "--clock", "wall", "--out", dir + "/run",
                                 "--force"},
        dir + "/host.log");
  }
  bool moving() {
    return cmds.wait_for(20.0, [](const auto& s) {
      int moving = 0;
      for (const auto& c : s) moving += c.zero() ? 0 : 1;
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
    CHECK(cmds.wait_for(2.0, [](const auto& s) { return !s.empty() && s.back().zero(); }));
  }
};

}  // namespace

TEST_CASE("ros.camera in the host: each malformed image stops the run on a fault naming it, zero velocity last") {
  REQUIRE(ready());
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
  ::ros::Publisher camera = ::ros::NodeHandle().advertise<sensor_msgs::Image>(kMalformedCamera, 4);
  for (const Case& c : cases) {
    const std::string name = c.name;
    CAPTURE(name);
    Repeater frames(30.0, [&] { camera.publish(image({})); });
    HostRun run(std::string("camera-") + c.name, true);
    REQUIRE(run.moving());
    frames.on = false;
    std::this_thread::sleep_for(std::chrono::milliseconds(40));
    camera.publish(image(c.image));
    run.check_fault("fault: camera input refused: ", c.reason, " on /m/camera");
  }
}

TEST_CASE("ros.points in the host: each malformed message stops the run on a fault naming it, zero velocity last") {
  REQUIRE(ready());
  const float inf = std::numeric_limits<float>::infinity();
  struct Case {
    const char* name;
    std::vector<std::array<float, 2>> points;
    double stamp_offset;
    const char* reason;
  };
  const Case cases[] = {
      {"count", {{300, 200}, {310, 210}}, 0.0, "2 points, 3 expected"},
      {"infinite", {{300, 200}, {inf, 210}, {320, 220}}, 0.0, "point 1 has an infinite u"},
      {"future", kGoodPoints, 5.0, "in the future"},
      {"old", kGoodPoints, -5.0, "s old"},
  };
  ::ros::Publisher points = ::ros::NodeHandle().advertise<geometry_msgs::PolygonStamped>(kMalformedPoints, 4);
  for (const Case& c : cases) {
    const std::string name = c.name;
    CAPTURE(name);
    Repeater perception(50.0, [&] { points.publish(polygon(kGoodPoints, 0.0)); });
    HostRun run(std::string("points-") + c.name, false);
    REQUIRE(run.moving());
    perception.on = false;
    std::this_thread::sleep_for(std::chrono::milliseconds(40));
    points.publish(polygon(c.points, c.stamp_offset));
    run.check_fault("fault: tracker input refused: ", c.reason, " on /m/points");
  }
}

TEST_CASE("ros.velocity in the host: a malformed state stops the run on the robot's fault, zero velocity last") {
  REQUIRE(ready());
  ::ros::Publisher points = ::ros::NodeHandle().advertise<geometry_msgs::PolygonStamped>(kMalformedPoints, 4);
  Repeater perception(50.0, [&] { points.publish(polygon(kGoodPoints, 0.0)); });
  HostRun run("velocity-nan", false);
  REQUIRE(run.moving());
  run.state.on = false;
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  PoseSpec bad;
  bad.position[1] = std::nan("");
  run.pose_pub.publish(pose(bad));
  run.check_fault("fault: robots[0] refused the command: state refused: ", "PoseStamped with a non-finite position",
                  " on /m/pose; zero velocity published");
}

TEST_CASE("ros.velocity: each malformed state is refused by command() with the rule, zero velocity published") {
  REQUIRE(ready());
  const auto context = [](Strings axes, const std::string& state_type) {
    Context c;
    for (const auto& s : softservo::ros::RosVelocityRobot::params())
      if (s.default_value()) c.params.set(s.name(), *s.default_value());
    const bool joints = state_type == "joint_state";
    c.params.set("command_topic", std::string(joints ? "/v/commands" : "/v/cmd_vel"));
    c.params.set("command_type", std::string(joints ? "float64_array" : "twist"));
    c.params.set("state_topic", std::string(joints ? "/v/joint_states" : "/v/pose"));
    c.params.set("state_type", state_type);
    c.params.set("axes", std::move(axes));
    c.params.set("stale_timeout", 2.0);
    c.period = 0.004;
    return c;
  };
  const auto run_case = [](softservo::ros::RosVelocityRobot& robot, CommandRecorder& cmds, Repeater& good,
                           const std::function<void()>& publish_bad, const char* reason, const char* topic) {
    robot.start();
    Vector u(2);
    u << 0.1, 0.1;
    REQUIRE(robot.command(u, 0.004).is_ok());
    REQUIRE(cmds.wait_for(2.0, [](const auto& s) { return !s.empty() && !s.back().zero(); }));
    good.on = false;
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    publish_bad();
    Status st;
    for (const double end = now_s() + 2.0; (st = robot.command(u, 0.004)).is_ok() && now_s() < end;)
      std::this_thread::sleep_for(std::chrono::milliseconds(4));
    INFO(st.message());
    CHECK_FALSE(st.is_ok());
    CHECK(st.message().find("state refused: ") != std::string::npos);
    CHECK(st.message().find(reason) != std::string::npos);
    CHECK(st.message().find(std::string("on ") + topic + "; zero velocity published") != std::string::npos);
    CHECK(cmds.wait_for(1.0, [](const auto& s) { return !s.empty() && s.back().zero(); }));
    CHECK(robot.stop().is_ok());
  };
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  {
    ::ros::Publisher pub = ::ros::NodeHandle().advertise<geometry_msgs::PoseStamped>("/v/pose", 4);
    CommandRecorder cmds("/v/cmd_vel", true);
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
      Repeater good(100.0, [&] { pub.publish(pose({})); });
      softservo::ros::RosVelocityRobot robot(context({"x", "rz"}, "pose"));
      run_case(
          robot, cmds, good, [&] { pub.publish(pose(c.pose)); }, c.reason, "/v/pose");
    }
  }
  ::ros::Publisher pub = ::ros::NodeHandle().advertise<sensor_msgs::JointState>("/v/joint_states", 4);
  CommandRecorder cmds("/v/commands", false);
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
  const auto joints = [](const JointCase* c) {
    sensor_msgs::JointState m;
    m.header.stamp = stamp_in(c ? c->stamp_offset : 0.0);
    m.name = {"shoulder", "elbow"};
    m.position.assign(c ? c->positions : 2, 2.0);
    m.position[0] = c ? c->first_position : 1.0;
    m.velocity.assign(c ? c->velocities : 0, 0.0);
    m.effort.assign(c ? c->efforts : 0, 0.0);
    return m;
  };
  for (const JointCase& c : cases) {
    const std::string name = c.name;
    CAPTURE(name);
    Repeater good(100.0, [&] { pub.publish(joints(nullptr)); });
    softservo::ros::RosVelocityRobot robot(context({"shoulder", "elbow"}, "joint_state"));
    run_case(
        robot, cmds, good, [&] { pub.publish(joints(&c)); }, c.reason, "/v/joint_states");
  }
}
