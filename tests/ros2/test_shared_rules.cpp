// What the ROS 1 and ROS 2 families share, without any middleware: the
// velocity rules through a recording Link (stale state, refused commands,
// zero on stop, the watchdog), the image decoding, the markers, and ROS 2's
// naming rules. Runs everywhere the ros2 tests are built.
#include "image_encoding.hpp"
#include "markers.hpp"
#include "ros2_names.hpp"
#include "telemetry_core.hpp"
#include "velocity_core.hpp"

#include <doctest/doctest.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <thread>

using namespace softservo;
using namespace softservo::ros_common;

namespace {

// Every command the core hands over, as the middleware would send it.
class RecordingLink final : public VelocityCore::Link {
 public:
  void send_twist(const double c[6]) override { add(std::vector<double>(c, c + 6)); }
  void send_array(const std::vector<double>& data) override { add(data); }
  bool has_subscriber() override { return true; }
  void flush() override { ++flushes; }
  std::vector<std::vector<double>> seen() {
    std::lock_guard<std::mutex> lock(mutex_);
    return seen_;
  }
  // Until the newest command is zero (or not), at most `seconds`.
  bool wait(double seconds, bool want_zero) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    do {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!seen_.empty()) {
          bool zero = true;
          for (double v : seen_.back()) zero = zero && v == 0.0;
          if (zero == want_zero) return true;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    } while (std::chrono::steady_clock::now() < end);
    return false;
  }
  std::atomic<int> flushes{0};

 private:
  void add(std::vector<double> v) {
    std::lock_guard<std::mutex> lock(mutex_);
    seen_.push_back(std::move(v));
  }
  std::mutex mutex_;
  std::vector<std::vector<double>> seen_;
};

VelocitySettings velocity(const std::string& cmd_type, const std::string& state_type, Strings axes) {
  VelocitySettings s;
  s.command_topic = "/c", s.state_topic = "/s", s.command_type = cmd_type, s.state_type = state_type;
  s.axes = std::move(axes);
  // A stale state takes 0.5 s here: the checks below must not depend on how
  // fast a loaded machine runs them.
  s.stale_timeout = 0.5, s.start_timeout = 5.0, s.max_velocity = 1.0, s.watchdog_periods = 5;
  return s;
}

}  // namespace

TEST_CASE("velocity core: the state maps by axis, commands are refused when stale, NaN or too fast; stop sends zero") {
  RecordingLink link;  // outlives the core, whose destructor may still publish through it
  VelocityCore core(velocity("twist", "pose", {"x", "-z"}), 0.004);
  const double position[3] = {0.5, 0.0, 2.0}, orientation[4] = {0, 0, 0, 1};
  core.deliver_pose(position, orientation, {});
  core.start(link, "test");
  Vector x(2);
  core.read(x);
  CHECK(x(0) == 0.5);
  CHECK(x(1) == -2.0);  // "-z"
  Vector u(2);
  u << 0.1, 0.2;
  REQUIRE(core.command(u).is_ok());
  REQUIRE(link.wait(5.0, false));
  const auto twist = link.seen().back();
  CHECK(twist[0] == 0.1);
  CHECK(twist[2] == -0.2);  // the sign flips both ways
  u(1) = std::nan("");
  CHECK_FALSE(core.command(u).is_ok());
  CHECK(link.wait(5.0, true));
  u << 2.0, 0.0;  // above max_velocity
  CHECK(core.command(u).message().find("max_velocity") != std::string::npos);
  u << 0.1, 0.1;
  core.deliver_pose(position, orientation, {});
  CHECK(core.command(u).is_ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(700));  // past stale_timeout
  const Status st = core.command(u);
  CHECK_FALSE(st.is_ok());
  CHECK(st.message().find("stale state") != std::string::npos);
  CHECK(link.wait(5.0, true));
  CHECK(core.stop().is_ok());
  CHECK(link.flushes > 0);
  // After stop()'s zero, the end of the robot's life sends nothing more (a
  // second zero would be one more write to a link that may be gone).
  const auto after_stop = link.seen().size();
  core.shutdown();
  CHECK(link.seen().size() == after_stop);
}

TEST_CASE("velocity core: a robot destroyed while moving, without stop(), is sent zero") {
  auto s = velocity("twist", "pose", {"x"});
  s.watchdog_periods = 1000;  // 4 s: the zero below is the destructor's, not the watchdog's
  RecordingLink link;
  VelocityCore core(s, 0.004);
  const double position[3] = {0, 0, 0}, orientation[4] = {0, 0, 0, 1};
  core.deliver_pose(position, orientation, {});
  core.start(link, "test");
  Vector u(1);
  u << 0.1;
  REQUIRE(core.command(u).is_ok());
  REQUIRE(link.wait(5.0, false));
  core.shutdown();
  CHECK(link.wait(5.0, true));
}

TEST_CASE("velocity core: joints by name into an array by index; the watchdog sends zero when commands stop") {
  auto s = velocity("float64_array", "joint_state", {"wrist", "-shoulder"});
  s.command_indices = {2, 0};
  s.command_size = 3;
  RecordingLink link;
  VelocityCore core(s, 0.004);
  const std::vector<std::string> names{"shoulder", "elbow", "wrist"};
  const double q[3] = {1.0, 2.0, 3.0};
  const auto name_at = [&](std::size_t k) -> const std::string& { return names[k]; };
  core.deliver_joints(names.size(), name_at, q, 3, 0, 0, {});
  core.start(link, "test");
  Vector x(2);
  core.read(x);
  CHECK(x(0) == 3.0);
  CHECK(x(1) == -1.0);
  Vector u(2);
  u << 0.5, 0.25;
  REQUIRE(core.command(u).is_ok());
  REQUIRE(link.wait(5.0, false));
  CHECK(link.seen().back() == std::vector<double>{-0.25, 0.0, 0.5});
  CHECK(link.wait(5.0, true));  // 5 periods without a command: zero
  core.shutdown();
}

TEST_CASE("velocity core: a bad axis or index is a configuration error naming the key") {
  CHECK_THROWS_WITH_AS(VelocityCore(velocity("twist", "pose", {"x", "elbow"}), 0.004), doctest::Contains("Cartesian"),
                       ConfigError);
  auto s = velocity("float64_array", "joint_state", {"a"});
  s.command_indices = {4};
  s.command_size = 2;
  CHECK_THROWS_AS(VelocityCore(s, 0.004), ConfigError);
}

TEST_CASE("image decoding: grey, colour orders, 16 bits big-endian, bad steps refused") {
  std::string why;
  cv::Mat out;
  const std::uint8_t rgb[6] = {255, 0, 0, 0, 0, 255};  // red, blue
  ImageView v{2, 1, 6, "rgb8", false, rgb, 6};
  REQUIRE(decode_image(v, "auto", out, why));
  REQUIRE(out.type() == CV_8UC3);
  CHECK(out.at<cv::Vec3b>(0, 0) == cv::Vec3b(0, 0, 255));  // BGR
  CHECK(out.at<cv::Vec3b>(0, 1) == cv::Vec3b(255, 0, 0));
  const std::uint8_t grey16[4] = {0x12, 0x34, 0xAB, 0xCD};  // big-endian 0x1234, 0xABCD
  ImageView g{2, 1, 4, "mono16", true, grey16, 4};
  REQUIRE(decode_image(g, "auto", out, why));
  REQUIRE(out.type() == CV_8UC1);
  CHECK(int(out.at<std::uint8_t>(0, 0)) == 0x12);
  CHECK(int(out.at<std::uint8_t>(0, 1)) == 0xAB);
  ImageView short_step{2, 2, 5, "rgb8", false, rgb, 6};
  CHECK_FALSE(decode_image(short_step, "auto", out, why));
  ImageView unknown{2, 1, 6, "32FC1", false, rgb, 6};
  CHECK_FALSE(decode_image(unknown, "auto", out, why));
  CHECK(why.find("32FC1") != std::string::npos);
  CHECK(std::string(encoding_of(cv::Mat(2, 2, CV_8UC3))) == "bgr8");
}

TEST_CASE("markers: pixels on their viewing ray in the camera frame; targets and error of the image points") {
  MarkerSettings s;
  s.frame_id = "camera", s.image_points = {0}, s.depth = 2.0, s.focal_length = 1000.0;
  s.principal_point = {320.0, 240.0};
  TelemetrySample sample;
  sample.points = PointSet(2);
  sample.points.uv << 420.0, 240.0, 320.0, 140.0;
  sample.points.valid = {1, 0};
  sample.eta = Vector(2), sample.target = Vector(2), sample.error = Vector(2);
  sample.eta << 420.0, 240.0;
  sample.target << 320.0, 340.0;
  sample.error = sample.eta - sample.target;
  std::vector<Marker> m;
  build_markers(s, sample, m);
  REQUIRE(m.size() == 5);
  REQUIRE(m[0].xyz.size() == 3);               // the valid point
  CHECK(m[0].xyz[0] == doctest::Approx(0.2));  // (420 − 320) · 2 / 1000
  CHECK(m[0].xyz[1] == doctest::Approx(0.0));
  CHECK(m[0].xyz[2] == 2.0);
  CHECK(m[1].xyz.size() == 3);  // the lost one
  REQUIRE(m[2].xyz.size() == 3);
  CHECK(m[2].xyz[1] == doctest::Approx(0.2));  // target v 340
  CHECK(m[3].type == Marker::LineList);
  CHECK(m[3].xyz.size() == 6);
  CHECK(m[4].text.find("|err|") != std::string::npos);
  sample.points.valid = {0, 0};
  sample.points.uv.setConstant(std::nan(""));
  build_markers(s, sample, m);
  CHECK(m[0].action == Marker::Delete);  // an empty list is deleted, not sent empty
}

TEST_CASE("ROS 2 names: rt/ topics, dds_ types, name rules, ROS_DOMAIN_ID") {
  using namespace softservo::ros2;
  CHECK(dds_topic("/sim/camera/image") == "rt/sim/camera/image");
  CHECK(dds_topic("chatter") == "rt/chatter");
  CHECK(dds_type("sensor_msgs/msg/Image") == "sensor_msgs::msg::dds_::Image_");
  CHECK(topic_name_error("/softservo/telemetry/state").empty());
  CHECK_FALSE(topic_name_error("/a//b").empty());
  CHECK_FALSE(topic_name_error("/a/b/").empty());
  CHECK_FALSE(topic_name_error("/a/9b").empty());
  CHECK_FALSE(topic_name_error("/a-b").empty());
  CHECK(ros_domain_id(nullptr) == 0);
  CHECK(ros_domain_id("") == 0);
  CHECK(ros_domain_id("42") == 42);
  CHECK_THROWS_AS(ros_domain_id("x1"), std::invalid_argument);
  CHECK_THROWS_AS(ros_domain_id("300"), std::invalid_argument);
}
