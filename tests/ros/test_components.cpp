// ros.camera, ros.velocity, ros.points and ros.telemetry in this process,
// against a real roscore and publishers and subscribers of this test: the
// fault paths with their latency (no frame, stale state, a NaN command), the
// axis mapping of both message families, invalid points, and the telemetry
// an observer publishes.
#include "ros_camera.hpp"
#include "ros_observer.hpp"
#include "ros_points.hpp"
#include "ros_telemetry.hpp"
#include "ros_velocity.hpp"

#include <cv_bridge/cv_bridge.h>
#include <doctest/doctest.h>
#include <geometry_msgs/PolygonStamped.h>
#include <geometry_msgs/PoseStamped.h>
#include <image_transport/image_transport.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <atomic>
#include <cmath>

using namespace softservo;
using namespace softservo::rostest;

namespace {

// Every declared default, so that a key a component gains needs no change here.
Params defaults(const std::vector<ParamSpec>& specs) {
  Params p;
  for (const auto& spec : specs)
    if (spec.default_value()) p.set(spec.name(), *spec.default_value());
  return p;
}

Context context(Params p, double period = 0.004) {
  Context c;
  c.params = std::move(p);
  c.period = period;
  return c;
}

// Publishes from its own thread at `hz` until stopped.
class Repeater {
 public:
  template <class F>
  Repeater(double hz, F f)
      : thread_([this, hz, f] {
          while (!quit_) {
            if (!paused_) f();
            std::this_thread::sleep_for(std::chrono::duration<double>(1.0 / hz));
          }
        }) {}
  ~Repeater() {
    quit_ = true;
    thread_.join();
  }
  void pause() { paused_ = true; }

 private:
  std::atomic<bool> quit_{false}, paused_{false};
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

}  // namespace

TEST_CASE("ros.camera: frames with their stamp, and no frame within timeout is a fault") {
  REQUIRE(ready());
  ::ros::NodeHandle nh;
  image_transport::ImageTransport it(nh);
  image_transport::Publisher pub = it.advertise("/t/camera", 2);
  const cv::Mat img(48, 64, CV_8UC1, cv::Scalar(90));
  Repeater cam(30.0, [&] {
    std_msgs::Header h;
    h.stamp = ::ros::Time::now() - ::ros::Duration(0.02);  // taken 20 ms before it was sent
    pub.publish(cv_bridge::CvImage(h, "mono8", img).toImageMsg());
  });
  Params p = defaults(softservo::ros::RosCamera::params());
  p.set("topic", std::string("/t/camera"));
  p.set("timeout", 0.3);
  p.set("transport", std::string("raw"));
  p.set("encoding", std::string("auto"));
  p.set("stamp", std::string("header"));
  p.set("master_timeout", 5.0);
  softservo::ros::RosCamera camera(context(p));
  camera.start();
  CHECK(camera.width() == 64);
  CHECK(camera.height() == 48);
  Frame f;
  double t0 = now_s(), last_t = -1;
  std::int64_t last_index = -1;
  int distinct = 0;
  while (now_s() - t0 < 0.5) {
    REQUIRE(camera.grab(now_s() - t0, f));
    if (f.index != last_index) {
      CHECK(f.t > last_t);
      CHECK(f.t <= now_s() - t0 - 0.019);  // the stamp's age moved the frame time back
      last_t = f.t;
      last_index = f.index;
      ++distinct;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(4));
  }
  CHECK(distinct >= 10);
  cam.pause();
  const double stopped = now_s();
  while (camera.grab(now_s() - t0, f) && now_s() - stopped < 2.0)
    std::this_thread::sleep_for(std::chrono::milliseconds(4));
  const double latency = now_s() - stopped;
  MESSAGE("ros.camera: no frame reported " << latency << " s after the last frame (timeout 0.3 s)");
  CHECK(latency >= 0.25);
  CHECK(latency < 0.3 + 0.2);
}

namespace {

Params velocity_params(const std::string& cmd, const std::string& state, const std::string& cmd_type,
                       const std::string& state_type, Strings axes) {
  Params p = defaults(softservo::ros::RosVelocityRobot::params());
  p.set("command_topic", cmd);
  p.set("command_type", cmd_type);
  p.set("state_topic", state);
  p.set("state_type", state_type);
  p.set("axes", std::move(axes));
  p.set("command_indices", Ints{});
  p.set("command_size", std::int64_t{0});
  p.set("frame_id", std::string("base"));
  p.set("stale_timeout", 0.2);
  p.set("start_timeout", 5.0);
  p.set("master_timeout", 5.0);
  p.set("watchdog_periods", std::int64_t{5});
  p.set("max_velocity", 1.0);
  return p;
}

}  // namespace

TEST_CASE("ros.velocity (twist, pose): stale state is a fault with zero velocity published; NaN refused") {
  REQUIRE(ready());
  ::ros::NodeHandle nh;
  ::ros::Publisher pose = nh.advertise<geometry_msgs::PoseStamped>("/t/pose", 4);
  CommandRecorder cmds("/t/cmd_vel", true);
  Repeater state(100.0, [&] {
    geometry_msgs::PoseStamped m;
    m.pose.position.x = 0.5;
    m.pose.position.y = -0.25;
    m.pose.position.z = 2.0;
    m.pose.orientation.w = 1.0;
    pose.publish(m);
  });
  softservo::ros::RosVelocityRobot robot(
      context(velocity_params("/t/cmd_vel", "/t/pose", "twist", "pose", {"x", "-y", "z"})));
  robot.start();
  Vector x(3);
  robot.read(x);
  CHECK(x(0) == doctest::Approx(0.5));
  CHECK(x(1) == doctest::Approx(0.25));  // "-y"
  CHECK(x(2) == doctest::Approx(2.0));
  Vector u(3);
  u << 0.1, 0.2, 0.3;
  CHECK(robot.command(u, 0.004).is_ok());
  REQUIRE(cmds.wait_for(2.0, [](auto s) { return !s.empty() && !s.back().zero(); }));
  const auto first = cmds.seen().back().v;
  CHECK(first[0] == doctest::Approx(0.1));
  CHECK(first[1] == doctest::Approx(-0.2));  // the sign flips both ways
  CHECK(first[2] == doctest::Approx(0.3));

  SUBCASE("NaN: refused, zero published") {
    u(1) = std::nan("");
    CHECK_FALSE(robot.command(u, 0.004).is_ok());
    CHECK(cmds.wait_for(1.0, [](auto s) { return !s.empty() && s.back().zero(); }));
  }
  SUBCASE("stale state: fault within stale_timeout, zero published") {
    u(1) = 0.2;
    state.pause();
    const double paused = now_s();
    Status st;
    while ((st = robot.command(u, 0.004)).is_ok() && now_s() - paused < 3.0)
      std::this_thread::sleep_for(std::chrono::milliseconds(4));
    const double latency = now_s() - paused;
    MESSAGE("ros.velocity: stale state reported " << latency
                                                  << " s after the last pose (stale_timeout 0.2 s): " << st.message());
    CHECK_FALSE(st.is_ok());
    CHECK(st.message().find("stale state") != std::string::npos);
    CHECK(latency < 0.2 + 0.2);
    CHECK(cmds.wait_for(1.0, [](auto s) { return !s.empty() && s.back().zero(); }));
  }
  CHECK(robot.stop().is_ok());
  CHECK(cmds.seen().back().zero());
}

TEST_CASE("ros.velocity (float64_array, joint_state): joints by name, data by index, watchdog") {
  REQUIRE(ready());
  ::ros::NodeHandle nh;
  ::ros::Publisher joints = nh.advertise<sensor_msgs::JointState>("/t/joint_states", 4);
  CommandRecorder cmds("/t/group_velocity/command", false);
  Repeater state(100.0, [&] {
    sensor_msgs::JointState m;
    m.name = {"shoulder", "elbow", "wrist"};
    m.position = {1.0, 2.0, 3.0};
    joints.publish(m);
  });
  Params p = velocity_params("/t/group_velocity/command", "/t/joint_states", "float64_array", "joint_state",
                             {"wrist", "-shoulder"});
  p.set("command_indices", Ints{2, 0});
  p.set("command_size", std::int64_t{3});
  softservo::ros::RosVelocityRobot robot(context(p));
  robot.start();
  Vector x(2);
  robot.read(x);
  CHECK(x(0) == doctest::Approx(3.0));
  CHECK(x(1) == doctest::Approx(-1.0));
  Vector u(2);
  u << 0.5, 0.25;
  CHECK(robot.command(u, 0.004).is_ok());
  REQUIRE(cmds.wait_for(2.0, [](auto s) { return !s.empty() && !s.back().zero(); }));
  const auto v = cmds.seen().back().v;
  REQUIRE(v.size() == 3);
  CHECK(v[0] == doctest::Approx(-0.25));
  CHECK(v[1] == 0.0);
  CHECK(v[2] == doctest::Approx(0.5));
  // No command for 5 periods while moving (a hung host): the watchdog sends zero.
  const double hung = now_s();
  REQUIRE(cmds.wait_for(1.0, [](auto s) { return !s.empty() && s.back().zero(); }));
  MESSAGE("ros.velocity: watchdog zero " << cmds.seen().back().t - hung
                                         << " s after the last command (5 periods = 0.02 s)");
  CHECK(robot.stop().is_ok());
}

TEST_CASE("ros.velocity: start() without state is an error naming the topic") {
  REQUIRE(ready());
  Params p = velocity_params("/t/nobody/cmd", "/t/nobody/pose", "twist", "pose", {"x"});
  p.set("start_timeout", 0.3);
  softservo::ros::RosVelocityRobot robot(context(p));
  try {
    robot.start();
    FAIL("start() did not throw");
  } catch (const Error& e) {
    CHECK(std::string(e.what()).find("/t/nobody/pose") != std::string::npos);
  }
  CHECK(robot.stop().is_ok());  // never commanded
}

TEST_CASE("ros.points: points by index, NaN invalid, no message within timeout invalidates all") {
  REQUIRE(ready());
  ::ros::NodeHandle nh;
  ::ros::Publisher pub = nh.advertise<geometry_msgs::PolygonStamped>("/t/points", 4);
  Repeater perception(50.0, [&] {
    geometry_msgs::PolygonStamped m;
    geometry_msgs::Point32 a, b, c;
    a.x = 10, a.y = 20, b.x = std::nanf(""), b.y = 5, c.x = 300.5, c.y = 200.25;
    m.polygon.points = {a, b, c};
    pub.publish(m);
  });
  Params p = defaults(softservo::ros::RosPoints::params());
  p.set("topic", std::string("/t/points"));
  p.set("count", std::int64_t{0});
  p.set("timeout", 0.2);
  p.set("master_timeout", 5.0);
  softservo::ros::RosPoints tracker(context(p));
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

TEST_CASE("ros.telemetry: the view's values on their topics, the state sequence, the overlay; on_cycle never waits") {
  REQUIRE(ready());
  ::ros::NodeHandle nh;
  std::mutex mutex;
  std::vector<std::string> states;
  std_msgs::Float64MultiArray last_A, last_err;
  long overlays = 0, errs = 0;
  unsigned overlay_width = 0;
  auto sub_state = nh.subscribe<std_msgs::String>("/t/telemetry/state", 10, [&](const std_msgs::String::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    states.push_back(m->data);
  });
  auto sub_A = nh.subscribe<std_msgs::Float64MultiArray>("/t/telemetry/A", 100,
                                                         [&](const std_msgs::Float64MultiArray::ConstPtr& m) {
                                                           std::lock_guard<std::mutex> lock(mutex);
                                                           last_A = *m;
                                                         });
  auto sub_err = nh.subscribe<std_msgs::Float64MultiArray>("/t/telemetry/err", 100,
                                                           [&](const std_msgs::Float64MultiArray::ConstPtr& m) {
                                                             std::lock_guard<std::mutex> lock(mutex);
                                                             last_err = *m;
                                                             ++errs;
                                                           });
  std::size_t marker_count = 0, marker_arrays = 0, first_points = 0;
  std::string marker_frame;
  auto sub_markers = nh.subscribe<visualization_msgs::MarkerArray>(
      "/t/telemetry/markers", 10, [&](const visualization_msgs::MarkerArray::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        ++marker_arrays;
        marker_count = m->markers.size();
        if (!m->markers.empty())
          marker_frame = m->markers[0].header.frame_id, first_points = m->markers[0].points.size();
      });
  auto sub_overlay =
      nh.subscribe<sensor_msgs::Image>("/t/telemetry/overlay", 10, [&](const sensor_msgs::Image::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        ++overlays;
        overlay_width = m->width;
      });
  Params p = defaults(softservo::ros::RosTelemetry::params());
  p.set("ns", std::string("/t/telemetry"));
  p.set("image_points", Ints{0});
  p.set("rate", 1000.0);  // every cycle of a 4 ms loop
  p.set("overlay", true);
  p.set("master_timeout", 5.0);
  p.set("linger", 0.3);
  softservo::ros::RosTelemetry tel(context(p));
  CHECK(tel.wants_overlay());
  CHECK_FALSE(tel.wants_frame());

  const int m = 2;
  Vector eta = Vector::Constant(m, 5.0), err = Vector::Constant(m, 1.0), target = Vector::Constant(m, 4.0);
  Vector u = Vector::Zero(m), x = Vector::Zero(m), pstate = Vector::Zero(m);
  Matrix A(m, m);
  A << 1.0, 2.0, 3.0, 4.0;
  PointSet pts(3);
  cv::Mat overlay(48, 64, CV_8UC3, cv::Scalar(10, 20, 30));
  auto view = [&](long n, RunState st, const char* reason, bool with_overlay) {
    return ObserverView{n * 0.004, n,      st,  reason,  eta,
                        err,       target, u,   x,       A,
                        pstate,    0.5,    pts, nullptr, with_overlay ? &overlay : nullptr};
  };
  tel.on_start(view(-1, RunState::Initialising, "", false));
  // Subscribers connect to the new publishers.
  for (double end = now_s() + 5.0;
       now_s() < end &&
       (sub_err.getNumPublishers() == 0 || sub_overlay.getNumPublishers() == 0 || sub_state.getNumPublishers() == 0 ||
        sub_A.getNumPublishers() == 0 || sub_markers.getNumPublishers() == 0);)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  std::vector<double> cycle_us;
  for (long n = 0; n < 250; ++n) {
    err(0) = static_cast<double>(n);
    const auto st = n < 50 ? RunState::Initialising : n < 200 ? RunState::Controlling : RunState::Holding;
    const auto t0 = std::chrono::steady_clock::now();
    tel.on_cycle(view(n, st, "", n % 8 == 0));
    cycle_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    std::this_thread::sleep_for(std::chrono::milliseconds(4));
  }
  tel.on_finish(view(249, RunState::Stopped, "converged", false));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const double worst_us = *std::max_element(cycle_us.begin(), cycle_us.end());
  std::nth_element(cycle_us.begin(), cycle_us.begin() + 125, cycle_us.end());
  const double median_us = cycle_us[125];
  std::lock_guard<std::mutex> lock(mutex);
  MESSAGE("ros.telemetry: " << errs << " err messages for 250 cycles, " << overlays << " overlays, on_cycle median "
                            << median_us << " us, worst " << worst_us << " us; states:" << [&] {
                                 std::string all;
                                 for (auto& s : states) all += " " + s;
                                 return all;
                               }());
  // A copy into the mailbox, never a wait on ROS (the worst case is the
  // machine's scheduling, not the observer: printed, not asserted).
  CHECK(median_us < 200.0);
  CHECK(errs > 100);
  REQUIRE(!last_err.data.empty());
  CHECK(last_err.data[0] == 249.0);  // the final sample
  REQUIRE(last_A.layout.dim.size() == 2);
  CHECK(last_A.layout.dim[0].label == "rows");
  CHECK(last_A.layout.dim[0].size == 2);
  CHECK(last_A.layout.dim[0].stride == 4);
  CHECK(last_A.layout.dim[1].size == 2);
  CHECK(last_A.data == std::vector<double>{1.0, 2.0, 3.0, 4.0});  // row-major
  CHECK(states == std::vector<std::string>{"initialising", "controlling", "holding", "converged"});
  CHECK(overlays > 10);
  CHECK(overlay_width == 64);
  // rviz markers: points, lost, targets, error, text, in the camera's frame.
  CHECK(marker_arrays > 100);
  CHECK(marker_count == 5);
  CHECK(marker_frame == "camera");
  CHECK(first_points == 3);  // the three tracked points
}
