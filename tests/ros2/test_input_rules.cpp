// The input rules both ROS families share (plugins/ros_common/input_rules.hpp),
// without a middleware: header stamps, image layouts, and what the camera,
// points and velocity cores do with a message that breaks a rule — refuse it,
// keep the reason, and fault (a failed start, grab() false with
// input_fault(), every point invalid with input_fault(), command() a fault
// with zero published). tests/ros and tests/ros2 publish the same messages
// through the real transports.
#include "camera_core.hpp"
#include "image_encoding.hpp"
#include "input_rules.hpp"
#include "points_core.hpp"
#include "velocity_core.hpp"
#include "wall_clock.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <mutex>
#include <thread>

using namespace softservo;
using namespace softservo::ros_common;

namespace {

Stamp stamp_at(double seconds) {
  const auto whole = static_cast<std::int64_t>(std::floor(seconds));
  return {whole, static_cast<std::uint32_t>((seconds - static_cast<double>(whole)) * 1e9)};
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

class ZeroLink final : public VelocityCore::Link {
 public:
  void send_twist(const double c[6]) override { add(std::vector<double>(c, c + 6)); }
  void send_array(const std::vector<double>& data) override { add(data); }
  bool has_subscriber() override { return true; }
  void flush() override {}
  bool last_is_zero() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (seen_.empty()) return false;
    for (double v : seen_.back())
      if (v != 0.0) return false;
    return true;
  }
  std::size_t count() {
    std::lock_guard<std::mutex> lock(mutex_);
    return seen_.size();
  }

 private:
  void add(std::vector<double> v) {
    std::lock_guard<std::mutex> lock(mutex_);
    seen_.push_back(std::move(v));
  }
  std::mutex mutex_;
  std::vector<std::vector<double>> seen_;
};

}  // namespace

TEST_CASE(
    "stamps: none is the arrival; ahead by more than max_stamp_lead, older than max_stamp_age, bad nanosec refused") {
  const StampRules rules;  // the defaults: 1 s of age, 0.1 s of lead
  CHECK(rules.max_stamp_age == 1.0);
  CHECK(rules.max_stamp_lead == 0.1);
  const double now = wall_now();
  CHECK(stamp_refusal({}, now, rules).empty());
  CHECK(stamp_refusal(stamp_at(now - 0.5), now, rules).empty());
  CHECK(stamp_refusal(stamp_at(now + 0.05), now, rules).empty());
  CHECK(contains(stamp_refusal(stamp_at(now + 2.5), now, rules), "in the future (max_stamp_lead 0.1 s)"));
  CHECK(contains(stamp_refusal(stamp_at(now - 30.0), now, rules), "s old (max_stamp_age 1 s)"));
  CHECK(contains(stamp_refusal({1, 0}, now, rules), "s old"));  // 1970
  CHECK(contains(stamp_refusal({-5, 0}, now, rules), "s old"));
  CHECK(contains(stamp_refusal({static_cast<std::int64_t>(now), 1000000000u}, now, rules), "nanosec 1000000000"));
  StampRules unchecked_age = rules;
  unchecked_age.max_stamp_age = 0.0;
  CHECK(stamp_refusal(stamp_at(now - 3600.0), now, unchecked_age).empty());
  CHECK_FALSE(stamp_refusal(stamp_at(now + 2.5), now, unchecked_age).empty());  // the lead still is
}

TEST_CASE("image decoding refuses a declared size or step that does not match the data, and images beyond the caps") {
  std::vector<std::uint8_t> data(64 * 48 * 4, 7);
  cv::Mat out;
  std::string why;
  const auto refused = [&](ImageView v, const char* part) {
    CAPTURE(part);
    why.clear();
    CHECK_FALSE(decode_image(v, "auto", out, why));
    CHECK(contains(why, part));
  };
  const ImageView good{64, 48, 64, "mono8", false, data.data(), 64 * 48};
  REQUIRE(decode_image(good, "auto", out, why));
  ImageView v = good;
  v.size = 64 * 48 + 1;  // more data than step x height
  refused(v, "step x height is 3072 bytes");
  v = good, v.size = 64 * 47;  // less
  refused(v, "step x height is 3072 bytes");
  v = good, v.step = 63;  // shorter than a row
  refused(v, "step shorter than a row");
  v = good, v.step = 65;  // a longer step that the data does not have
  refused(v, "step x height is 3120 bytes");
  v = good, v.width = 0;
  refused(v, "no pixels");
  v = good, v.height = kMaxImageSide + 1, v.step = 1;
  refused(v, "larger than 16384 px a side");
  v = {kMaxImageSide, kMaxImageSide, 4 * kMaxImageSide, "bgra8", false, data.data(), data.size()};  // 1 GiB declared
  refused(v, "more than 256 MiB");
  v = {3, 2, 7, "mono16", false, data.data(), 14};  // 16-bit rows on an odd step
  refused(v, "step not a whole number of channels");
  v = {3, 2, 6, "yuv422", false, data.data(), 12};
  refused(v, "odd width");
  v = good, v.encoding = "32FC1";
  refused(v, "unsupported encoding '32FC1'");
  v = good, v.encoding = "";
  refused(v, "unsupported encoding ''");
  // What passes the rules converts without an exception, the smallest Bayer image included.
  for (const char* e : {"bayer_rggb8", "bayer_bggr8", "bayer_gbrg8", "bayer_grbg8"}) {
    CAPTURE(e);
    why.clear();
    const bool one_pixel = decode_image({1, 1, 1, e, false, data.data(), 1}, "auto", out, why);
    CHECK(one_pixel == why.empty());
    CHECK(decode_image({2, 2, 2, e, false, data.data(), 4}, "bgr8", out, why));
  }
}

TEST_CASE(
    "camera mailbox: a refused first message fails start(); a later one makes grab() false, input_fault() says why") {
  CameraSettings s;
  s.topic = "/cam", s.encoding = "auto", s.stamp = "header", s.timeout = 1.0;
  std::vector<std::uint8_t> px(8 * 6 * 3, 50);
  const ImageView good{8, 6, 8, "mono8", false, px.data(), 48};
  {
    FrameMailbox frames(s);
    ImageView bad = good;
    bad.size = 47;
    frames.deliver(bad, {}, wall_now());
    CHECK_THROWS_WITH(frames.wait_first("test.camera"),
                      doctest::Contains("refused the first message: image 8x6 step 8 with 47 bytes of mono8"));
  }
  const auto after_first = [&](const ImageView& bad, const Stamp& stamp, const char* part) {
    CAPTURE(part);
    FrameMailbox frames(s);
    frames.deliver(good, {}, wall_now());
    frames.wait_first("test.camera");
    Frame f;
    REQUIRE(frames.grab(0.0, f));
    CHECK(frames.input_fault() == nullptr);
    frames.deliver(bad, stamp, wall_now());
    frames.deliver(good, {}, wall_now());  // a good one after it does not undo the refusal
    CHECK_FALSE(frames.grab(0.004, f));
    REQUIRE(frames.input_fault() != nullptr);
    CHECK(contains(frames.input_fault(), part));
    CHECK(contains(frames.input_fault(), "on /cam"));
  };
  ImageView bad = good;
  bad.encoding = "yuv420";
  after_first(bad, {}, "unsupported encoding 'yuv420'");
  bad = good, bad.step = 9;
  after_first(bad, {}, "step x height is 54 bytes");
  after_first({4, 3, 4, "mono8", false, px.data(), 12}, {}, "image 4x3, the stream started at 8x6");
  after_first(good, stamp_at(wall_now() + 5.0), "in the future");
  after_first(good, stamp_at(wall_now() - 5.0), "s old");
  // stamp = "arrival": the stamps are not the frames' times, and not checked.
  s.stamp = "arrival";
  FrameMailbox arrival(s);
  arrival.deliver(good, stamp_at(wall_now() - 3600.0), wall_now());
  arrival.wait_first("test.camera");
  Frame f;
  CHECK(arrival.grab(0.0, f));
  CHECK(arrival.input_fault() == nullptr);
}

TEST_CASE(
    "points mailbox: another size, an infinite coordinate, a stamp out of bounds are refused; NaN is a lost point") {
  PointsSettings s;
  s.topic = "/pts", s.count = 0, s.timeout = 1.0;
  const float three[9] = {10, 20, 0, std::nanf(""), 5, 0, 30, 40, 0};
  {
    PointsMailbox points(s);
    const float inf[3] = {std::numeric_limits<float>::infinity(), 1, 0};
    points.deliver(inf, 1, 3, {}, wall_now());
    PointSet ps;
    CHECK_THROWS_WITH(points.init("test.points", ps), doctest::Contains("point 0 has an infinite u on /pts"));
  }
  {
    PointsMailbox points(s);
    std::vector<float> many(3 * (kMaxPoints + 1), 1.0f);
    points.deliver(many.data(), kMaxPoints + 1, 3, {}, wall_now());
    PointSet ps;
    CHECK_THROWS_WITH(points.init("test.points", ps), doctest::Contains("1001 points, more than 1000"));
  }
  const auto after_first = [&](const float* xyz, std::size_t n, const Stamp& stamp, const char* part) {
    CAPTURE(part);
    PointsMailbox points(s);
    points.deliver(three, 3, 3, {}, wall_now());
    PointSet ps;
    points.init("test.points", ps);
    REQUIRE(ps.size() == 3);
    CHECK(ps.valid[0] == 1);
    CHECK(ps.valid[1] == 0);  // NaN: lost, not malformed
    CHECK(points.input_fault() == nullptr);
    points.deliver(xyz, n, 3, stamp, wall_now());
    points.deliver(three, 3, 3, {}, wall_now());
    points.track(ps);
    CHECK(ps.valid[0] == 0);
    CHECK(ps.valid[2] == 0);
    REQUIRE(points.input_fault() != nullptr);
    CHECK(contains(points.input_fault(), part));
  };
  after_first(three, 2, {}, "2 points, 3 expected");
  const float neg_inf[9] = {10, 20, 0, 1, -std::numeric_limits<float>::infinity(), 0, 30, 40, 0};
  after_first(neg_inf, 3, {}, "point 1 has an infinite v on /pts");
  after_first(three, 3, stamp_at(wall_now() + 5.0), "in the future");
  after_first(three, 3, stamp_at(wall_now() - 5.0), "s old");
}

TEST_CASE("velocity core: a refused state makes command() a fault naming the rule, with zero published") {
  const auto settings = [](const std::string& state_type, Strings axes) {
    VelocitySettings s;
    s.command_topic = "/c", s.state_topic = "/s", s.command_type = "twist", s.state_type = state_type;
    if (state_type == "joint_state") s.command_type = "float64_array";
    s.axes = std::move(axes);
    s.stale_timeout = 5.0, s.start_timeout = 5.0, s.max_velocity = 1.0, s.watchdog_periods = 1000;
    return s;
  };
  const double position[3] = {0.5, 0.0, 2.0}, unit[4] = {0, 0, 0, 1};
  // The robot moves, then one malformed state message arrives: the next
  // command is refused with its reason, zero goes out, and it stays so.
  const auto refused_after_motion = [&](VelocityCore& core, const std::function<void()>& bad, const char* part) {
    CAPTURE(part);
    ZeroLink link;
    core.start(link, "test");
    Vector u = Vector::Constant(core.dof(), 0.1);
    REQUIRE(core.command(u).is_ok());
    bad();
    const Status st = core.command(u);
    CHECK_FALSE(st.is_ok());
    CHECK(contains(st.message(), "state refused: "));
    CHECK(contains(st.message(), part));
    CHECK(contains(st.message(), "on /s; zero velocity published"));
    for (int i = 0; i < 500 && !link.last_is_zero(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    CHECK(link.last_is_zero());
    CHECK_FALSE(core.command(u).is_ok());  // kept: the run stops on it
    CHECK(core.stop().is_ok());
    CHECK(link.last_is_zero());
    core.shutdown();
  };
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  const auto pose_case = [&](Strings axes, const double* p, const double* q, const Stamp& stamp, const char* part) {
    VelocityCore core(settings("pose", std::move(axes)), 0.004);
    core.deliver_pose(position, unit, {});
    refused_after_motion(
        core, [&] { core.deliver_pose(p, q, stamp); }, part);
  };
  const double nan_position[3] = {0.5, nan, 2.0}, inf_position[3] = {inf, 0, 0};
  const double nan_q[4] = {0, 0, nan, 1}, half_q[4] = {0, 0, 0, 0.5}, zero_q[4] = {0, 0, 0, 0};
  pose_case({"x", "z"}, nan_position, unit, {}, "PoseStamped with a non-finite position");
  pose_case({"x", "z"}, inf_position, unit, {}, "PoseStamped with a non-finite position");
  pose_case({"x", "z"}, position, nan_q, {}, "PoseStamped with a non-finite orientation");
  pose_case({"x", "rz"}, position, half_q, {}, "orientation of norm 0.5");
  pose_case({"x", "z"}, position, unit, stamp_at(wall_now() + 3.0), "in the future");
  pose_case({"x", "z"}, position, unit, stamp_at(wall_now() - 3.0), "s old");
  {
    // Without a rotational axis the orientation is not read: a position-only
    // publisher may leave it all zero.
    VelocityCore core(settings("pose", {"x", "z"}), 0.004);
    core.deliver_pose(position, zero_q, {});
    ZeroLink link;
    core.start(link, "test");
    CHECK(core.command(Vector::Constant(2, 0.1)).is_ok());
    core.shutdown();
  }
  const std::vector<std::string> names{"shoulder", "elbow"};
  const auto name_at = [&](std::size_t k) -> const std::string& { return names[k]; };
  const double q[2] = {1.0, 2.0}, q_nan[2] = {nan, 2.0};
  const auto joints_case = [&](const double* p, std::size_t n, std::size_t vel, std::size_t eff, const Stamp& stamp,
                               const char* part) {
    VelocityCore core(settings("joint_state", {"shoulder", "elbow"}), 0.004);
    core.deliver_joints(2, name_at, q, 2, 0, 0, {});
    refused_after_motion(
        core, [&] { core.deliver_joints(2, name_at, p, n, vel, eff, stamp); }, part);
  };
  joints_case(q, 1, 0, 0, {}, "JointState with 2 names, 1 positions, 0 velocities, 0 efforts");
  joints_case(q, 2, 1, 0, {}, "JointState with 2 names, 2 positions, 1 velocities");
  joints_case(q, 2, 2, 3, {}, "3 efforts");
  joints_case(q_nan, 2, 2, 2, {}, "joint shoulder at nan");
  joints_case(q, 2, 0, 0, stamp_at(wall_now() + 3.0), "in the future");
  {
    // A message of another publisher, without our joints, is not malformed:
    // ignored (the state would go stale), never a fault.
    VelocityCore core(settings("joint_state", {"shoulder", "elbow"}), 0.004);
    core.deliver_joints(2, name_at, q, 2, 0, 0, {});
    const std::vector<std::string> gripper{"finger"};
    const double g[1] = {nan};
    core.deliver_joints(1, [&](std::size_t k) -> const std::string& { return gripper[k]; }, g, 1, 0, 0, {});
    ZeroLink link;
    core.start(link, "test");
    CHECK(core.command(Vector::Constant(2, 0.1)).is_ok());
    core.shutdown();
  }
  {
    // Refused before the first state: start() fails with the reason.
    VelocityCore core(settings("pose", {"x"}), 0.004);
    core.deliver_pose(nan_position, unit, {});
    ZeroLink link;
    CHECK_THROWS_WITH(core.start(link, "test"), doctest::Contains("refused the state: PoseStamped with a non-finite"));
  }
}
