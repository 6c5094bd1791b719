// ros2.camera, ros2.velocity, ros2.points and ros2.telemetry in this
// process, against publishers and subscriptions of this test on a DDS
// domain of its own (loopback only): the fault paths with their latency (no
// frame, stale state, a NaN command), both message families' mapping, invalid
// points, and the telemetry topics with ROS 2's types and QoS (the state
// latched: a late subscriber still gets it).
#include "dds_peers.hpp"
#include "geometry_msgs.h"
#include "ros2_camera.hpp"
#include "ros2_points.hpp"
#include "ros2_telemetry.hpp"
#include "ros2_velocity.hpp"
#include "sensor_msgs.h"
#include "std_msgs.h"
#include "visualization_msgs.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cmath>

using namespace softservo;
using namespace softservo::ros2test;
using softservo::ros2::Publication;
using softservo::ros2::Qos;

namespace {

double wall() { return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count(); }

Context context(const std::vector<ParamSpec>& specs, std::initializer_list<std::pair<const char*, Value>> values) {
  Context c;
  for (const auto& s : specs)
    if (s.default_value()) c.params.set(s.name(), *s.default_value());
  for (const auto& [k, v] : values) c.params.set(k, v);
  c.period = 0.004;
  return c;
}

void ready() { REQUIRE(domain().id() >= 100); }

}  // namespace

TEST_CASE("ros2.camera: frames with their stamp (sensor-data QoS), and no frame within timeout is a fault") {
  ready();
  Publication pub(&sensor_msgs_msg_dds__Image__desc, "/t/camera", Qos::SensorData, "test");
  std::vector<std::uint8_t> pixels(64 * 48, 90);
  char enc[] = "mono8", frame[] = "cam";
  Repeater cam(30.0, [&] {
    sensor_msgs_msg_dds__Image_ m{};
    softservo::ros2::set_stamp(m.header.stamp, wall() - 0.02);  // taken 20 ms before it was sent
    m.header.frame_id = frame;
    m.width = 64, m.height = 48, m.step = 64, m.encoding = enc;
    softservo::ros2::view(m.data, pixels.data(), pixels.size());
    pub.write(&m);
  });
  softservo::ros2::Ros2Camera camera(
      context(softservo::ros2::Ros2Camera::params(), {{"topic", std::string("/t/camera")}, {"timeout", 0.3}}));
  camera.start();
  CHECK(camera.width() == 64);
  CHECK(camera.height() == 48);
  Frame f;
  const double t0 = now_s();
  double last_t = -1;
  std::int64_t last_index = -1;
  int distinct = 0;
  while (now_s() - t0 < 0.5) {
    REQUIRE(camera.grab(now_s() - t0, f));
    if (f.index != last_index) {
      CHECK(f.t > last_t);
      CHECK(f.t <= now_s() - t0 - 0.019);  // the stamp's age moved the frame time back
      CHECK(f.image.type() == CV_8UC1);
      last_t = f.t, last_index = f.index, ++distinct;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(4));
  }
  CHECK(distinct >= 10);
  cam.pause();
  const double stopped = now_s();
  while (camera.grab(now_s() - t0, f) && now_s() - stopped < 2.0)
    std::this_thread::sleep_for(std::chrono::milliseconds(4));
  const double latency = now_s() - stopped;
  MESSAGE("ros2.camera: no frame reported " << latency << " s after the last frame (timeout 0.3 s)");
  CHECK(latency >= 0.25);
  CHECK(latency < 0.3 + 0.2);
}

TEST_CASE("ros2.camera: no publisher is an error naming the topic") {
  ready();
  softservo::ros2::Ros2Camera camera(
      context(softservo::ros2::Ros2Camera::params(), {{"topic", std::string("/t/nobody")}, {"timeout", 0.2}}));
  CHECK_THROWS_WITH(camera.start(), doctest::Contains("/t/nobody"));
}

namespace {

std::vector<double> twist_of(const void* s) {
  const auto& t = static_cast<const geometry_msgs_msg_dds__TwistStamped_*>(s)->twist;
  return {t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z};
}
std::vector<double> array_of(const void* s) {
  const auto& d = static_cast<const std_msgs_msg_dds__Float64MultiArray_*>(s)->data;
  return {d._buffer, d._buffer + d._length};
}
auto last_zero = [](const auto& s) { return !s.empty() && all_zero(s.back().v); };
auto last_moving = [](const auto& s) { return !s.empty() && !all_zero(s.back().v); };

}  // namespace

TEST_CASE("ros2.velocity (twist, pose): stale state is a fault with zero velocity published; NaN refused") {
  ready();
  Publication pose(&geometry_msgs_msg_dds__PoseStamped__desc, "/t/pose", Qos::Default, "test");
  Recorder<std::vector<double>> cmds(&geometry_msgs_msg_dds__TwistStamped__desc, "/t/cmd_vel", Qos::Default, twist_of);
  Repeater state(100.0, [&] {
    geometry_msgs_msg_dds__PoseStamped_ m{};
    char frame[] = "base";
    m.header.frame_id = frame;
    m.pose.position = {0.5, -0.25, 2.0};
    m.pose.orientation.w = 1.0;
    pose.write(&m);
  });
  softservo::ros2::Ros2VelocityRobot robot(
      context(softservo::ros2::Ros2VelocityRobot::params(), {{"command_topic", std::string("/t/cmd_vel")},
                                                             {"state_topic", std::string("/t/pose")},
                                                             {"axes", Strings{"x", "-y", "z"}},
                                                             {"max_velocity", 1.0}}));
  robot.start();
  Vector x(3);
  robot.read(x);
  CHECK(x(0) == doctest::Approx(0.5));
  CHECK(x(1) == doctest::Approx(0.25));  // "-y"
  CHECK(x(2) == doctest::Approx(2.0));
  Vector u(3);
  u << 0.1, 0.2, 0.3;
  CHECK(robot.command(u, 0.004).is_ok());
  REQUIRE(cmds.wait_for(2.0, last_moving));
  const auto first = cmds.seen().back().v;
  CHECK(first[0] == doctest::Approx(0.1));
  CHECK(first[1] == doctest::Approx(-0.2));  // the sign flips both ways
  CHECK(first[2] == doctest::Approx(0.3));

  SUBCASE("NaN: refused, zero published") {
    u(1) = std::nan("");
    CHECK_FALSE(robot.command(u, 0.004).is_ok());
    CHECK(cmds.wait_for(1.0, last_zero));
  }
  SUBCASE("stale state: fault within stale_timeout, zero published") {
    state.pause();
    const double paused = now_s();
    Status st;
    while ((st = robot.command(u, 0.004)).is_ok() && now_s() - paused < 3.0)
      std::this_thread::sleep_for(std::chrono::milliseconds(4));
    const double latency = now_s() - paused;
    MESSAGE("ros2.velocity: stale state reported " << latency
                                                   << " s after the last pose (stale_timeout 0.2 s): " << st.message());
    CHECK_FALSE(st.is_ok());
    CHECK(st.message().find("stale state") != std::string::npos);
    CHECK(latency < 0.2 + 0.2);
    CHECK(cmds.wait_for(1.0, last_zero));
  }
  CHECK(robot.stop().is_ok());
  CHECK(all_zero(cmds.seen().back().v));
}

TEST_CASE("ros2.velocity (float64_array, joint_state): joints by name, data by index, watchdog") {
  ready();
  Publication joints(&sensor_msgs_msg_dds__JointState__desc, "/t/joint_states", Qos::Default, "test");
  Recorder<std::vector<double>> cmds(&std_msgs_msg_dds__Float64MultiArray__desc, "/t/forward_velocity/commands",
                                     Qos::Default, array_of);
  Repeater state(100.0, [&] {
    char a[] = "shoulder", b[] = "elbow", c[] = "wrist", empty[] = "";
    char* names[3] = {a, b, c};
    double q[3] = {1.0, 2.0, 3.0};
    sensor_msgs_msg_dds__JointState_ m{};
    m.header.frame_id = empty;
    softservo::ros2::view(m.name, names, 3);
    softservo::ros2::view(m.position, q, 3);
    joints.write(&m);
  });
  softservo::ros2::Ros2VelocityRobot robot(context(softservo::ros2::Ros2VelocityRobot::params(),
                                                   {{"command_topic", std::string("/t/forward_velocity/commands")},
                                                    {"command_type", std::string("float64_array")},
                                                    {"state_topic", std::string("/t/joint_states")},
                                                    {"state_type", std::string("joint_state")},
                                                    {"axes", Strings{"wrist", "-shoulder"}},
                                                    {"command_indices", Ints{2, 0}},
                                                    {"command_size", std::int64_t{3}}}));
  robot.start();
  Vector x(2);
  robot.read(x);
  CHECK(x(0) == doctest::Approx(3.0));
  CHECK(x(1) == doctest::Approx(-1.0));
  Vector u(2);
  u << 0.5, 0.25;
  CHECK(robot.command(u, 0.004).is_ok());
  REQUIRE(cmds.wait_for(2.0, last_moving));
  CHECK(cmds.seen().back().v == std::vector<double>{-0.25, 0.0, 0.5});
  const double hung = now_s();
  REQUIRE(cmds.wait_for(1.0, last_zero));
  MESSAGE("ros2.velocity: watchdog zero " << cmds.seen().back().t - hung
                                          << " s after the last command (5 periods = 0.02 s)");
  CHECK(robot.stop().is_ok());
}

TEST_CASE("ros2.velocity: start() without state is an error naming the topic; a bad topic name a config error") {
  ready();
  softservo::ros2::Ros2VelocityRobot robot(
      context(softservo::ros2::Ros2VelocityRobot::params(), {{"command_topic", std::string("/t/nobody/cmd")},
                                                             {"state_topic", std::string("/t/nobody/pose")},
                                                             {"axes", Strings{"x"}},
                                                             {"start_timeout", 0.3}}));
  CHECK_THROWS_WITH(robot.start(), doctest::Contains("/t/nobody/pose"));
  CHECK(robot.stop().is_ok());  // never commanded
  CHECK_THROWS_AS(softservo::ros2::Ros2VelocityRobot(context(softservo::ros2::Ros2VelocityRobot::params(),
                                                             {{"command_topic", std::string("/t/bad-name")}})),
                  ConfigError);
}

TEST_CASE("ros2.points: points by index, NaN invalid, no message within timeout invalidates all") {
  ready();
  Publication pub(&geometry_msgs_msg_dds__PolygonStamped__desc, "/t/points", Qos::Default, "test");
  Repeater perception(50.0, [&] {
    geometry_msgs_msg_dds__Point32_ p[3] = {{10, 20, 0}, {std::nanf(""), 5, 0}, {300.5f, 200.25f, 0}};
    geometry_msgs_msg_dds__PolygonStamped_ m{};
    char empty[] = "";
    m.header.frame_id = empty;
    softservo::ros2::view(m.polygon.points, p, 3);
    pub.write(&m);
  });
  softservo::ros2::Ros2Points tracker(
      context(softservo::ros2::Ros2Points::params(), {{"topic", std::string("/t/points")}, {"timeout", 0.2}}));
  CHECK(tracker.point_count() == -1);
  PointSet s;
  tracker.init(nullptr, TrackContext{0.0, empty_vector()}, s);
  REQUIRE(s.size() == 3);
  CHECK(s.valid[0] == 1);
  CHECK(s.valid[1] == 0);
  CHECK(s.valid[2] == 1);
  CHECK(s.uv(4) == doctest::Approx(300.5));
  CHECK(s.uv(5) == doctest::Approx(200.25));
  perception.pause();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  tracker.track(nullptr, TrackContext{0.0, empty_vector()}, s);
  CHECK(s.valid[0] == 0);
  CHECK(s.valid[2] == 0);
}

TEST_CASE("ros2.telemetry: the view's values on their topics, markers, the overlay; the state latched") {
  ready();
  using Array = std::pair<std::vector<std::uint32_t>, std::vector<double>>;  // dims' sizes and strides, data
  auto array = [](const void* s) {
    const auto& m = *static_cast<const std_msgs_msg_dds__Float64MultiArray_*>(s);
    Array a;
    for (std::uint32_t i = 0; i < m.layout.dim._length; ++i)
      a.first.push_back(m.layout.dim._buffer[i].size), a.first.push_back(m.layout.dim._buffer[i].stride);
    a.second.assign(m.data._buffer, m.data._buffer + m.data._length);
    return a;
  };
  Recorder<Array> A(&std_msgs_msg_dds__Float64MultiArray__desc, "/t/telemetry/A", Qos::Default, array);
  Recorder<Array> err(&std_msgs_msg_dds__Float64MultiArray__desc, "/t/telemetry/err", Qos::Default, array);
  Recorder<std::vector<int>> markers(
      &visualization_msgs_msg_dds__MarkerArray__desc, "/t/telemetry/markers", Qos::Default, [](const void* s) {
        const auto& m = static_cast<const visualization_msgs_msg_dds__MarkerArray_*>(s)->markers;
        std::vector<int> points;  // points per marker
        for (std::uint32_t i = 0; i < m._length; ++i) points.push_back(static_cast<int>(m._buffer[i].points._length));
        return points;
      });
  Recorder<std::uint32_t> overlay(
      &sensor_msgs_msg_dds__Image__desc, "/t/telemetry/overlay", Qos::SensorData,
      [](const void* s) { return static_cast<const sensor_msgs_msg_dds__Image_*>(s)->width; });
  auto text = [](const void* s) { return std::string(static_cast<const std_msgs_msg_dds__String_*>(s)->data); };
  auto states = std::make_unique<Recorder<std::string>>(&std_msgs_msg_dds__String__desc, "/t/telemetry/state",
                                                        Qos::Default, text);
  softservo::ros2::Ros2Telemetry tel(
      context(softservo::ros2::Ros2Telemetry::params(), {{"ns", std::string("/t/telemetry")},
                                                         {"rate", 1000.0},
                                                         {"overlay", true},
                                                         {"image_points", Ints{0}},
                                                         {"linger", 0.3}}));
  CHECK(tel.wants_overlay());
  const int m = 2;
  Vector eta = Vector::Constant(m, 5.0), e = Vector::Constant(m, 1.0), target = Vector::Constant(m, 4.0);
  Vector u = Vector::Zero(m), x = Vector::Zero(m), pstate = Vector::Zero(m);
  Matrix Ahat(m, m);
  Ahat << 1.0, 2.0, 3.0, 4.0;
  PointSet pts(3);
  pts.uv << 100, 100, 200, 200, 300, 300;
  cv::Mat image(48, 64, CV_8UC3, cv::Scalar(10, 20, 30));
  auto view = [&](long n, RunState st, const char* reason, bool with_overlay) {
    return ObserverView{n * 0.004, n,      st,  reason,  eta,
                        e,         target, u,   x,       Ahat,
                        pstate,    0.5,    pts, nullptr, with_overlay ? &image : nullptr};
  };
  tel.on_start(view(-1, RunState::Initialising, "", false));
  for (double end = now_s() + 5.0; now_s() < end && (err.publishers() == 0 || A.publishers() == 0 ||
                                                     markers.publishers() == 0 || overlay.publishers() == 0);)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  for (long n = 0; n < 250; ++n) {
    e(0) = static_cast<double>(n);
    const auto st = n < 50 ? RunState::Initialising : n < 200 ? RunState::Controlling : RunState::Holding;
    tel.on_cycle(view(n, st, "", n % 8 == 0));
    std::this_thread::sleep_for(std::chrono::milliseconds(4));
  }
  // A subscriber that joins now still gets the newest state (transient local).
  Recorder<std::string> late(&std_msgs_msg_dds__String__desc, "/t/telemetry/state", Qos::Latched, text);
  CHECK(late.wait_for(2.0, [](const auto& s) { return !s.empty() && s.back().v == "holding"; }));
  tel.on_finish(view(249, RunState::Stopped, "converged", false));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto seen_states = states->seen();
  std::vector<std::string> sequence;
  for (const auto& s : seen_states) sequence.push_back(s.v);
  CHECK(sequence == std::vector<std::string>{"initialising", "controlling", "holding", "converged"});
  const auto errs = err.seen();
  MESSAGE("ros2.telemetry: " << errs.size() << " err samples for 250 cycles, " << overlay.seen().size() << " overlays, "
                             << markers.seen().size() << " marker arrays");
  CHECK(errs.size() > 100);
  REQUIRE(!errs.empty());
  CHECK(errs.back().v.second[0] == 249.0);  // the final sample
  REQUIRE(!A.seen().empty());
  CHECK(A.seen().back().v.first == std::vector<std::uint32_t>{2, 4, 2, 2});    // rows (size, stride), cols
  CHECK(A.seen().back().v.second == std::vector<double>{1.0, 2.0, 3.0, 4.0});  // row-major
  REQUIRE(!markers.seen().empty());
  CHECK(markers.seen().back().v == std::vector<int>{3, 0, 1, 2, 0});  // points, lost, target, error line, text
  CHECK(overlay.seen().size() > 10);
  CHECK(!overlay.seen().empty());
  if (!overlay.seen().empty()) CHECK(overlay.seen().back().v == 64u);
}
