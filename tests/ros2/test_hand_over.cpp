// The hand-overs between threads that both ROS families share, driven as the
// middleware and the host drive them, without a middleware: a receive thread
// delivering frames, points and states while the loop grabs, tracks, reads
// and commands; the velocity core's publisher thread; the telemetry core's
// publisher thread behind on_cycle. Each value handed over must arrive whole
// (never half of one message and half of the next). Label `threads`: the
// ThreadSanitizer run (scripts/test-tsan.sh) checks the same runs for races.
#include "camera_core.hpp"
#include "points_core.hpp"
#include "telemetry_core.hpp"
#include "velocity_core.hpp"
#include "wall_clock.hpp"

#include <doctest/doctest.h>
#include <opencv2/core.hpp>

#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <thread>

using namespace softservo;
using namespace softservo::ros_common;

namespace {

// Runs f(i) for i = 0, 1, ... on its own thread until destroyed.
class Feeder {
 public:
  template <class F>
  explicit Feeder(F f)
      : thread_([this, f] {
          for (long i = 0; !quit_.load(); ++i) {
            f(i);
            std::this_thread::sleep_for(std::chrono::microseconds(200));
          }
        }) {}
  ~Feeder() {
    quit_.store(true);
    thread_.join();
  }

 private:
  std::atomic<bool> quit_{false};
  std::thread thread_;
};

void for_a_while(double seconds, const std::function<void()>& f) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    f();
    std::this_thread::sleep_for(std::chrono::microseconds(300));
  }
}

class CountingLink final : public VelocityCore::Link {
 public:
  void send_twist(const double c[6]) override { record(c[0]); }
  void send_array(const std::vector<double>& data) override { record(data[0]); }
  bool has_subscriber() override { return true; }
  void flush() override {}
  long sent() const { return sent_.load(); }
  double last() {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_;
  }

 private:
  void record(double v) {
    std::lock_guard<std::mutex> lock(mutex_);
    last_ = v;
    sent_.fetch_add(1);
  }
  std::mutex mutex_;
  double last_ = -1.0;
  std::atomic<long> sent_{0};
};

// Every sample the publisher thread is handed, checked whole where it runs.
class RecordingTelemetry final : public TelemetryCore {
 public:
  explicit RecordingTelemetry(const TelemetrySettings& s) : TelemetryCore(s) {}
  ~RecordingTelemetry() override { stop_thread(); }
  std::atomic<long> published{0}, torn{0};
  std::string final_state;  // read after on_finish (which joins the thread)

 protected:
  void connect() override {}
  void publish(const TelemetrySample& s, bool, const std::vector<Marker>&) override {
    // Every value of a cycle's view is its loop time: a sample mixing two
    // cycles would show two.
    const bool whole = (s.eta.array() == s.t).all() && (s.u.array() == s.t).all() && (s.jacobian.array() == s.t).all();
    if (!whole) torn.fetch_add(1);
    published.fetch_add(1);
    final_state = s.state;
  }
  bool state_subscribed() override { return false; }
};

}  // namespace

TEST_CASE("camera mailbox: frames from a receive thread while grab() copies them out arrive whole") {
  CameraSettings s;
  s.topic = "/cam", s.encoding = "auto", s.stamp = "header", s.timeout = 2.0;
  FrameMailbox frames(s);
  Feeder receive([&](long i) {
    std::vector<std::uint8_t> px(64 * 48, static_cast<std::uint8_t>(i % 251));
    frames.deliver({64, 48, 64, "mono8", false, px.data(), px.size()}, {}, wall_now());
  });
  frames.wait_first("test.camera");
  Frame f;
  long torn = 0, distinct = 0;
  std::int64_t last = -1;
  double t = 0.0;
  for_a_while(0.3, [&] {
    REQUIRE(frames.grab(t += 0.004, f));
    double lo = 0, hi = 0;
    cv::minMaxLoc(f.image, &lo, &hi);
    if (lo != hi) ++torn;
    if (f.index != last) ++distinct, last = f.index;
  });
  CHECK(torn == 0);
  CHECK(distinct >= 2);
  CHECK(frames.input_fault() == nullptr);
}

TEST_CASE("points mailbox: messages from a receive thread while track() copies them arrive whole") {
  PointsSettings s;
  s.topic = "/pts", s.count = 0, s.timeout = 2.0;
  PointsMailbox points(s);
  Feeder receive([&](long i) {
    const auto v = static_cast<float>(i % 1000);
    const float xyz[12] = {v, v, 0, v, v, 0, v, v, 0, v, v, 0};
    points.deliver(xyz, 4, 3, {}, wall_now());
  });
  PointSet ps;
  points.init("test.points", ps);
  long torn = 0;
  for_a_while(0.3, [&] {
    points.track(ps);
    if ((ps.uv.array() != ps.uv(0)).any()) ++torn;
  });
  CHECK(torn == 0);
  CHECK(points.input_fault() == nullptr);
}

TEST_CASE("velocity core: states from a receive thread, commands from the loop, the publisher thread between them") {
  VelocitySettings s;
  s.command_topic = "/c", s.state_topic = "/s", s.command_type = "twist", s.state_type = "pose";
  s.axes = {"x", "y"};
  s.stale_timeout = 2.0, s.start_timeout = 5.0, s.max_velocity = 1.0, s.watchdog_periods = 3;
  VelocityCore core(s, 0.002);
  Feeder receive([&](long i) {
    const double p = static_cast<double>(i);
    const double position[3] = {p, p, 0}, orientation[4] = {0, 0, 0, 1};
    core.deliver_pose(position, orientation, {});
  });
  CountingLink link;
  core.start(link, "test");
  Vector x(2), u(2), logged(2);
  long torn = 0;
  for_a_while(0.3, [&] {
    core.read(x);
    if (x(0) != x(1)) ++torn;
    u.setConstant(0.5);
    REQUIRE(core.command(u).is_ok());
    core.log_values(logged);
  });
  CHECK(torn == 0);
  CHECK(link.sent() > 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the watchdog's zero, from the publisher thread
  CHECK(link.last() == 0.0);
  CHECK(core.stop().is_ok());
  CHECK(link.last() == 0.0);
  core.shutdown();
}

TEST_CASE("telemetry core: on_cycle hands whole samples to the publisher thread; the stop reason comes last") {
  TelemetrySettings s;
  s.ns = "/t", s.rate = 10000.0, s.linger = 0.0;
  s.markers.enabled = false;
  s.markers.principal_point = {319.5, 239.5};
  RecordingTelemetry telemetry(s);
  Vector v(3);
  Matrix a(3, 3);
  PointSet points(2);
  const auto view = [&](double t, long cycle, RunState state, const char* reason) {
    v.setConstant(t);
    a.setConstant(t);
    return ObserverView{t, cycle, state, reason, v, v, v, v, v, a, v, t, points, nullptr, nullptr};
  };
  telemetry.on_start(view(0.0, -1, RunState::Initialising, ""));
  long cycles = 0;
  for_a_while(0.3, [&] {
    ++cycles;
    telemetry.on_cycle(view(0.001 * static_cast<double>(cycles), cycles, RunState::Controlling, ""));
  });
  telemetry.on_finish(view(0.001 * static_cast<double>(cycles + 1), cycles + 1, RunState::Stopped, "converged"));
  CHECK(telemetry.torn.load() == 0);
  CHECK(telemetry.published.load() >= 2);
  CHECK(telemetry.final_state == "converged");
}
