// The ROS 2 cell as two processes: softservo-sim-node2 serving
// configs/sim_point_2dof_vision.toml and `softservo run
// configs/ros2/sim_point_2dof.toml --clock wall`, joined only by DDS on a
// domain of this test (loopback only). This process watches the command
// topic and the run's own ros2.telemetry. Asserts: the task converges in
// bounded wall time, with telemetry (state sequence, H, rviz markers, the
// overlay image) seen while it runs; points from a perception node and
// forward-velocity-controller commands converge too; killing the node makes
// the host stop on a stale-state fault within the stale-state timeout, with
// zero velocity as its last command; SIGINT and SIGTERM to the host publish
// zero velocity and leave complete outputs; ROS_LOCALHOST_ONLY alone (no
// CYCLONEDDS_URI) joins the two; the conformance suite passes for the ros2
// library with the node as its peer.
#include "../command_runner.hpp"
#include "dds_peers.hpp"
#include "geometry_msgs.h"
#include "sensor_msgs.h"
#include "std_msgs.h"
#include "visualization_msgs.h"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <csignal>
#include <filesystem>

using namespace softservo::ros2test;
using softservo::ros2::Qos;
namespace fs = std::filesystem;

namespace {

const std::string kBin = std::string(SOFTSERVO_BINARY_DIR) + "/bin/";
const std::string kVision = std::string(SOFTSERVO_SOURCE_DIR) + "/configs/sim_point_2dof_vision.toml";
const std::string kHost = std::string(SOFTSERVO_SOURCE_DIR) + "/configs/ros2/sim_point_2dof.toml";
constexpr double kStaleTimeout = 0.2;  // robots[0].stale_timeout of kHost

std::vector<double> twist_of(const void* s) {
  const auto& t = static_cast<const geometry_msgs_msg_dds__TwistStamped_*>(s)->twist;
  return {t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z};
}
std::vector<double> array_of(const void* s) {
  const auto& d = static_cast<const std_msgs_msg_dds__Float64MultiArray_*>(s)->data;
  return {d._buffer, d._buffer + d._length};
}

// One cell: a fresh node (the world starts at rest) and the host.
struct Cell {
  std::string dir;
  std::unique_ptr<Recorder<std::vector<double>>> cmds;
  std::unique_ptr<ChildProcess> node, host;

  explicit Cell(const std::string& name, const std::vector<std::string>& node_options = {}, bool twist = true)
      : dir(domain().dir() + "/" + name) {
    fs::create_directories(dir);
    cmds = std::make_unique<Recorder<std::vector<double>>>(
        twist ? &geometry_msgs_msg_dds__TwistStamped__desc : &std_msgs_msg_dds__Float64MultiArray__desc,
        twist ? "/sim/robots0/cmd_twist" : "/sim/robots0/command", Qos::Default, twist ? twist_of : array_of);
    std::vector<std::string> argv{kBin + "softservo-sim-node2", kVision};
    argv.insert(argv.end(), node_options.begin(), node_options.end());
    node = std::make_unique<ChildProcess>(argv, dir + "/node.log");
  }
  bool node_ready() {
    const double end = now_s() + 30.0;
    while (now_s() < end && node->running()) {
      if (node->log().find("serving") != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  void start_host(const std::string& config, std::vector<std::string> extra = {}) {
    std::vector<std::string> argv{kBin + "softservo", "run", config, "--clock", "wall", "--out", dir + "/run"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    host = std::make_unique<ChildProcess>(argv, dir + "/host.log");
  }
  nlohmann::json summary() const {
    const std::string text = read_text(dir + "/run/summary.json");
    return text.empty() ? nlohmann::json() : nlohmann::json::parse(text);
  }
  bool moving(double seconds) {
    return cmds->wait_for(seconds, [](const auto& s) { return !s.empty() && !all_zero(s.back().v); });
  }
};

}  // namespace

TEST_CASE("the cell converges over ROS 2; its own ros2.telemetry publishes states, H, markers and the overlay") {
  Cell cell("converge");
  auto text = [](const void* s) { return std::string(static_cast<const std_msgs_msg_dds__String_*>(s)->data); };
  Recorder<std::string> states(&std_msgs_msg_dds__String__desc, "/softservo/telemetry/state", Qos::Latched, text);
  Recorder<double> H(&std_msgs_msg_dds__Float64__desc, "/softservo/telemetry/H", Qos::Default,
                     [](const void* s) { return static_cast<const std_msgs_msg_dds__Float64_*>(s)->data; });
  Recorder<std::string> markers(
      &visualization_msgs_msg_dds__MarkerArray__desc, "/softservo/telemetry/markers", Qos::Default, [](const void* s) {
        const auto& m = static_cast<const visualization_msgs_msg_dds__MarkerArray_*>(s)->markers;
        std::string frames;
        for (std::uint32_t i = 0; i < m._length; ++i) frames += m._buffer[i].header.frame_id;
        return std::to_string(m._length) + " " + frames.substr(0, 6);
      });
  Recorder<std::string> overlay(&sensor_msgs_msg_dds__Image__desc, "/softservo/telemetry/overlay", Qos::SensorData,
                                [](const void* s) {
                                  const auto& m = *static_cast<const sensor_msgs_msg_dds__Image_*>(s);
                                  return std::to_string(m.width) + "x" + std::to_string(m.height) + " " + m.encoding;
                                });
  REQUIRE_MESSAGE(cell.node_ready(), cell.node->log());
  const double t0 = now_s();
  cell.start_host(kHost, {"--set", "observers[0].overlay=true"});
  const int rc = cell.host->wait(60.0);
  const double wall = now_s() - t0;
  INFO(cell.host->log());
  REQUIRE(rc == 0);
  const auto s = cell.summary();
  CHECK(s["converged"] == true);
  MESSAGE("converged over ROS 2 (DDS domain " << domain().id() << "): converge_time_s = " << s["converge_time_s"]
                                              << " (loop time), process wall time " << wall << " s, final error norm "
                                              << s["final_error_norm"] << " px");
  CHECK(wall < 40.0);
  REQUIRE(!cell.cmds->seen().empty());
  CHECK(all_zero(cell.cmds->seen().back().v));  // stop() after convergence: at rest
  std::vector<std::string> seq;
  for (const auto& st : states.seen()) seq.push_back(st.v);
  std::string all;
  for (const auto& st : seq) all += " " + st;
  MESSAGE("telemetry from the run itself: " << H.seen().size() << " H samples, " << markers.seen().size()
                                            << " marker arrays, " << overlay.seen().size() << " overlay images ("
                                            << (overlay.seen().empty() ? "" : overlay.seen().back().v)
                                            << "); states seen:" << all);
  CHECK(H.seen().size() > 50);
  REQUIRE(!seq.empty());
  CHECK(std::find(seq.begin(), seq.end(), "controlling") != seq.end());
  CHECK(seq.back() == "converged");
  REQUIRE(!markers.seen().empty());
  CHECK(markers.seen().back().v == "5 camera");
  CHECK(overlay.seen().size() > 10);  // the sim renders 30 fps: one overlay per new frame
  if (!overlay.seen().empty()) CHECK(overlay.seen().back().v == "640x480 bgr8");
}

TEST_CASE("points from a perception node and forward-velocity-controller commands: the cell converges") {
  Cell cell("points-joints", {"--track"}, false);
  REQUIRE_MESSAGE(cell.node_ready(), cell.node->log());
  cell.start_host(std::string(SOFTSERVO_SOURCE_DIR) + "/configs/ros2/sim_point_2dof_points.toml");
  const int rc = cell.host->wait(60.0);
  INFO(cell.host->log());
  CHECK(rc == 0);
  MESSAGE("points + joint group over ROS 2: converge_time_s = " << cell.summary()["converge_time_s"]);
  REQUIRE(!cell.cmds->seen().empty());
  CHECK(all_zero(cell.cmds->seen().back().v));
}

TEST_CASE("killing the node: the host stops on a stale-state fault with zero velocity last") {
  Cell cell("kill-node");
  REQUIRE_MESSAGE(cell.node_ready(), cell.node->log());
  cell.start_host(kHost);
  REQUIRE_MESSAGE(cell.moving(20.0), cell.host->log());
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  cell.node->signal(SIGKILL);
  const double killed = now_s();
  const int rc = cell.host->wait(10.0);
  INFO(cell.host->log());
  CHECK(rc == 1);
  const auto s = cell.summary();
  const std::string reason = s.value("stop_reason", std::string());
  CHECK(reason.find("fault") != std::string::npos);
  CHECK(reason.find("stale state") != std::string::npos);
  // The last command is zero: the one stop() published after the fault.
  const auto seen = cell.cmds->seen();
  REQUIRE(!seen.empty());
  CHECK(all_zero(seen.back().v));
  const double last_zero = seen.back().t - killed;
  MESSAGE("node killed: last command (zero) published " << last_zero << " s later (stale_timeout " << kStaleTimeout
                                                        << " s); host exited " << now_s() - killed
                                                        << " s later: " << reason);
  CHECK(last_zero > kStaleTimeout - 0.05);  // not before the state could be stale
  CHECK(last_zero < kStaleTimeout + 0.25);
}

TEST_CASE("SIGINT and SIGTERM to the host: zero velocity published, complete outputs") {
  for (int sig : {SIGINT, SIGTERM}) {
    CAPTURE(sig);
    Cell cell(sig == SIGINT ? "sigint" : "sigterm");
    REQUIRE_MESSAGE(cell.node_ready(), cell.node->log());
    cell.start_host(kHost);
    REQUIRE_MESSAGE(cell.moving(20.0), cell.host->log());
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    cell.host->signal(sig);
    const double sent = now_s();
    const int rc = cell.host->wait(10.0);
    INFO(cell.host->log());
    CHECK(rc == 1);
    const auto s = cell.summary();
    CHECK(s.value("stop_reason", std::string()) == "interrupted");
    const auto seen = cell.cmds->seen();
    REQUIRE(!seen.empty());
    CHECK(all_zero(seen.back().v));
    CHECK(seen.back().t - sent < 0.5);
    const std::string log = read_text(cell.dir + "/run/log.csv");
    REQUIRE(!log.empty());
    CHECK(log.back() == '\n');
    const long rows = static_cast<long>(std::count(log.begin(), log.end(), '\n')) - 1;
    CHECK(rows == s.value("cycles", -1L));
  }
}

TEST_CASE("ROS_LOCALHOST_ONLY=1 without CYCLONEDDS_URI (Humble's localhost-only nodes): the cell converges") {
  // Both processes as a ROS 2 Humble user starts them: no Cyclone
  // configuration, only ROS_LOCALHOST_ONLY (and this test's domain).
  const std::string dir = domain().dir() + "/localhost-only";
  fs::create_directories(dir);
  const std::vector<std::string> env{"env", "-u", "CYCLONEDDS_URI", "ROS_LOCALHOST_ONLY=1"};
  auto with_env = [&](std::vector<std::string> argv) {
    argv.insert(argv.begin(), env.begin(), env.end());
    return argv;
  };
  ChildProcess node(with_env({kBin + "softservo-sim-node2", kVision}), dir + "/node.log");
  bool serving = false;
  for (double end = now_s() + 30.0; now_s() < end && node.running() && !serving;) {
    serving = node.log().find("serving") != std::string::npos;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  REQUIRE_MESSAGE(serving, node.log());
  ChildProcess host(with_env({kBin + "softservo", "run", kHost, "--clock", "wall", "--out", dir + "/run"}),
                    dir + "/host.log");
  const int rc = host.wait(60.0);
  INFO(host.log());
  CHECK(rc == 0);
  const std::string text = read_text(dir + "/run/summary.json");
  REQUIRE(!text.empty());
  MESSAGE("localhost-only: converge_time_s = " << nlohmann::json::parse(text)["converge_time_s"]);
}

TEST_CASE("conformance of the ros2 library with softservo-sim-node2 as the peer") {
  Cell cell("conformance");
  REQUIRE_MESSAGE(cell.node_ready(), cell.node->log());
  const std::string out =
      softservo::testing::run_command(kBin + "softservo conformance " + std::string(SOFTSERVO_PLUGIN_DIR) +
                                      "/softservo_ros2.so --set topic=/sim/camera/image --set "
                                      "state_topic=/sim/robots0/pose --set command_topic=/sim/robots0/cmd_twist")
          .output;
  INFO(out);
  CHECK(out.find("0 failed") != std::string::npos);
  for (const char* line :
       {"PASS  ros2.camera        timestamps", "PASS  ros2.velocity      stop", "PASS  ros2.velocity      no-alloc",
        "PASS  ros2.velocity      non-finite", "SKIP  ros2.points        translation", "PASS  ros2.telemetry     run",
        "PASS  ros2.telemetry     no-alloc"})
    CHECK_MESSAGE(out.find(line) != std::string::npos, line);
}
