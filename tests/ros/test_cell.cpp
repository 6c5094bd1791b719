// The ROS cell as two processes: softservo-sim-node serving
// configs/sim_point_2dof_vision.toml and `softservo run
// configs/ros/sim_point_2dof.toml --clock wall`, joined only by a roscore of
// this test. This process watches the command topic. Asserts: the task
// converges in bounded wall time; killing the node makes the host stop on a
// fault within the stale-state timeout, with zero velocity as its last
// command; SIGINT and SIGTERM to the host publish zero velocity and leave
// complete outputs; `rostopic list` sees the topics, the telemetry ones
// published by the run itself (its ros.telemetry observer, with the overlay
// image); the conformance suite
// passes for the ros library with the node (started by the launch file) as
// its peer; a camera topic replayed from a bag drives the tracker; points
// from a perception node and joint-group commands converge too.
#include "../command_runner.hpp"
#include "ros_observer.hpp"

#include <doctest/doctest.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/Float64.h>
#include <std_msgs/String.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <sstream>

using namespace softservo::rostest;
namespace fs = std::filesystem;

namespace {

const std::string kBin = std::string(SOFTSERVO_BINARY_DIR) + "/bin/";
const std::string kVision = std::string(SOFTSERVO_SOURCE_DIR) + "/configs/sim_point_2dof_vision.toml";
const std::string kHost = std::string(SOFTSERVO_SOURCE_DIR) + "/configs/ros/sim_point_2dof.toml";
constexpr double kStaleTimeout = 0.2;  // robots[0].stale_timeout of kHost

// One cell: a fresh node (the world starts at rest) and the host.
struct Cell {
  std::string dir;
  std::unique_ptr<ChildProcess> node, host;
  std::unique_ptr<CommandRecorder> cmds;

  explicit Cell(const std::string& name, const std::vector<std::string>& node_options = {},
                const std::string& command_topic = "/sim/robots0/cmd_twist", bool twist = true)
      : dir(shared_core().dir() + "/" + name) {
    fs::create_directories(dir);
    cmds = std::make_unique<CommandRecorder>(command_topic, twist);
    std::vector<std::string> argv{kBin + "softservo-sim-node", kVision};
    argv.insert(argv.end(), node_options.begin(), node_options.end());
    node = std::make_unique<ChildProcess>(argv, dir + "/node.log");
  }
  // Waits until the node serves (its pose topic is advertised).
  bool node_ready() {
    const double end = now_s() + 30.0;
    while (now_s() < end && node->running()) {
      if (node->log().find("serving") != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  void start_host(std::vector<std::string> extra = {}) {
    std::vector<std::string> argv{kBin + "softservo", "run", kHost, "--clock", "wall", "--out", dir + "/run"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    host = std::make_unique<ChildProcess>(argv, dir + "/host.log");
  }
  nlohmann::json summary() const {
    const std::string text = read_text(dir + "/run/summary.json");
    return text.empty() ? nlohmann::json() : nlohmann::json::parse(text);
  }
  // The host is moving the arm (a non-zero command was published).
  bool moving(double seconds) {
    return cmds->wait_for(seconds, [](const auto& s) { return !s.empty() && !s.back().zero(); });
  }
};

// Recorded by the converge test (doctest runs the test cases in file order).
std::string bag_path() { return shared_core().dir() + "/camera.bag"; }

bool ready() {
  if (!shared_core().ready()) {
    MESSAGE("roscore did not start: " << shared_core().log());
    return false;
  }
  softservo::ros::ensure_node(10.0, "test");
  return true;
}

}  // namespace

TEST_CASE("the cell converges over ROS; its own ros.telemetry publishes while it runs; rostopic sees the topics") {
  REQUIRE(ready());
  Cell cell("converge");
  REQUIRE_MESSAGE(cell.node_ready(), cell.node->log());
  // The run's telemetry, as rqt_plot would see it.
  ::ros::NodeHandle nh;
  std::mutex mutex;
  std::vector<double> H;
  std::vector<std::string> states;
  std::string topics_during;
  ::ros::Subscriber h_sub =
      nh.subscribe<std_msgs::Float64>("/softservo/telemetry/H", 100, [&](const std_msgs::Float64::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        H.push_back(m->data);
      });
  ::ros::Subscriber state_sub =
      nh.subscribe<std_msgs::String>("/softservo/telemetry/state", 10, [&](const std_msgs::String::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        states.push_back(m->data);
      });
  // The overlay the run's own ros.telemetry publishes (overlay = true below).
  long overlays = 0;
  unsigned overlay_width = 0, overlay_height = 0;
  std::string overlay_encoding;
  ::ros::Subscriber overlay_sub =
      nh.subscribe<sensor_msgs::Image>("/softservo/telemetry/overlay", 10, [&](const sensor_msgs::Image::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        ++overlays;
        overlay_width = m->width, overlay_height = m->height, overlay_encoding = m->encoding;
      });
  // The camera topic of this run, for the replay test below.
  auto bag = std::make_unique<ChildProcess>(
      std::vector<std::string>{"rosbag", "record", "-O", bag_path(), "/sim/camera/image"}, cell.dir + "/rosbag.log");
  const double t0 = now_s();
  cell.start_host({"--set", "observers[0].overlay=true"});
  if (cell.moving(20.0)) topics_during = softservo::testing::run_command("rostopic list").output;
  const int rc = cell.host->wait(60.0);
  const double wall = now_s() - t0;
  INFO(cell.host->log());
  REQUIRE(rc == 0);
  const auto s = cell.summary();
  CHECK(s["converged"] == true);
  MESSAGE("converged over ROS: converge_time_s = " << s["converge_time_s"] << " (loop time), process wall time " << wall
                                                   << " s, final error norm " << s["final_error_norm"] << " px");
  CHECK(wall < 40.0);
  CHECK(cell.cmds->seen().back().zero());  // stop() after convergence: at rest
  for (const char* t :
       {"/sim/camera/image", "/sim/robots0/pose", "/sim/robots0/cmd_twist", "/softservo/telemetry/eta",
        "/softservo/telemetry/err", "/softservo/telemetry/u", "/softservo/telemetry/A", "/softservo/telemetry/H",
        "/softservo/telemetry/state", "/softservo/telemetry/x", "/softservo/telemetry/p", "/softservo/telemetry/t",
        "/softservo/telemetry/points", "/softservo/telemetry/overlay", "/softservo/telemetry/markers"})
    CHECK_MESSAGE(topics_during.find(t) != std::string::npos, t << " not in: " << topics_during);
  // SIGINT to rosbag's group: its recorder closes the bag (renames
  // camera.bag.active), which may outlast the python wrapper that started it.
  bag->signal(SIGINT);
  for (double end = now_s() + 5.0; now_s() < end && !fs::exists(bag_path());)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  bag.reset();
  std::lock_guard<std::mutex> lock(mutex);
  MESSAGE("telemetry from the run itself: " << H.size() << " H messages, " << overlays << " overlay images ("
                                            << overlay_width << "x" << overlay_height << " " << overlay_encoding
                                            << "); states seen:" << [&] {
                                                 std::string all;
                                                 for (auto& st : states) all += " " + st;
                                                 return all;
                                               }());
  CHECK(H.size() > 50);
  REQUIRE(!states.empty());
  CHECK(std::find(states.begin(), states.end(), "controlling") != states.end());
  CHECK(states.back() == "converged");
  CHECK(overlays > 10);  // the sim renders 30 fps: one overlay per new frame
  CHECK(overlay_encoding == "bgr8");
  CHECK(overlay_width > 0);
}

TEST_CASE("points from a perception node and joint-group commands: the cell converges") {
  // The node tracks its own frames (--track: a lab's perception node); the
  // host has no camera (ros.points) and drives the arm as a ros_control
  // joint-group velocity controller with joint states.
  REQUIRE(ready());
  Cell cell("points-joints", {"--track"}, "/sim/robots0/command", false);
  REQUIRE_MESSAGE(cell.node_ready(), cell.node->log());
  cell.host = std::make_unique<ChildProcess>(
      std::vector<std::string>{
          kBin + "softservo", "run", std::string(SOFTSERVO_SOURCE_DIR) + "/configs/ros/sim_point_2dof_points.toml",
          "--clock", "wall", "--out", cell.dir + "/run", "--set", "robots[0].command_type=\"float64_array\"", "--set",
          "robots[0].command_topic=\"/sim/robots0/command\"", "--set", "robots[0].state_type=\"joint_state\"", "--set",
          "robots[0].state_topic=\"/sim/robots0/state\""},
      cell.dir + "/host.log");
  const int rc = cell.host->wait(60.0);
  INFO(cell.host->log());
  CHECK(rc == 0);
  MESSAGE("points + joint group: converge_time_s = " << cell.summary()["converge_time_s"]);
  CHECK(cell.cmds->seen().back().zero());
}

TEST_CASE("killing the node: the host stops on a stale-state fault with zero velocity last") {
  REQUIRE(ready());
  Cell cell("kill-node");
  REQUIRE_MESSAGE(cell.node_ready(), cell.node->log());
  cell.start_host();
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
  // The last command is zero: the one stop() published after the fault
  // (the law itself may command zero now and then, so the first zero after
  // the kill proves nothing).
  const auto seen = cell.cmds->seen();
  REQUIRE(!seen.empty());
  CHECK(seen.back().zero());
  const double last_zero = seen.back().t - killed;
  MESSAGE("node killed: last command (zero) published " << last_zero << " s later (stale_timeout " << kStaleTimeout
                                                        << " s); host exited " << now_s() - killed
                                                        << " s later: " << reason);
  CHECK(last_zero > kStaleTimeout - 0.05);  // not before the state could be stale
  CHECK(last_zero < kStaleTimeout + 0.25);
}

TEST_CASE("SIGINT and SIGTERM to the host: zero velocity published, complete outputs") {
  REQUIRE(ready());
  for (int sig : {SIGINT, SIGTERM}) {
    CAPTURE(sig);
    Cell cell(sig == SIGINT ? "sigint" : "sigterm");
    REQUIRE_MESSAGE(cell.node_ready(), cell.node->log());
    cell.start_host();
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
    CHECK(seen.back().zero());
    CHECK(seen.back().t - sent < 0.5);
    // log.csv: a header and one complete row per cycle.
    const std::string log = read_text(cell.dir + "/run/log.csv");
    REQUIRE(!log.empty());
    CHECK(log.back() == '\n');
    const long rows = static_cast<long>(std::count(log.begin(), log.end(), '\n')) - 1;
    CHECK(rows == s.value("cycles", -1L));
  }
}

TEST_CASE("the launch file starts the node; conformance of the ros library with it as the peer") {
  REQUIRE(ready());
  const std::string dir = shared_core().dir() + "/launch";
  fs::create_directories(dir);
  ::setenv("ROS_PACKAGE_PATH", (std::string(SOFTSERVO_SOURCE_DIR) + "/tools/ros_launch").c_str(), 1);
  ::setenv("SOFTSERVO_BIN", kBin.c_str(), 1);
  ChildProcess launch({"roslaunch", "softservo_sim", "sim_node.launch", "config:=" + kVision}, dir + "/roslaunch.log");
  bool serving = false;
  for (double end = now_s() + 30.0; now_s() < end && launch.running() && !serving;) {
    serving = launch.log().find("serving 1 robot(s) and a camera on /sim") != std::string::npos;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  REQUIRE_MESSAGE(serving, launch.log());
  const std::string out =
      softservo::testing::run_command(kBin + "softservo conformance " + std::string(SOFTSERVO_PLUGIN_DIR) +
                                      "/softservo_ros.so" +
                                      " --set topic=/sim/camera/image --set state_topic=/sim/robots0/pose --set "
                                      "command_topic=/sim/robots0/cmd_twist")
          .output;
  INFO(out);
  CHECK(out.find("0 failed") != std::string::npos);
  // no-alloc counts the calling thread: roscpp's own threads (a state
  // message arriving, the publisher serialising a command) do not count.
  for (const char* line :
       {"PASS  ros.camera         timestamps", "PASS  ros.velocity       stop", "PASS  ros.velocity       no-alloc",
        "PASS  ros.velocity       non-finite", "SKIP  ros.points         translation", "PASS  ros.telemetry      run",
        "PASS  ros.telemetry      no-alloc"})
    CHECK_MESSAGE(out.find(line) != std::string::npos, line);
}

TEST_CASE("a camera topic replayed from a bag drives the tracker") {
  REQUIRE(ready());
  REQUIRE_MESSAGE(fs::exists(bag_path()), "no bag: the converge test records it");
  const std::string dir = shared_core().dir() + "/replay";
  fs::create_directories(dir);
  ChildProcess host({kBin + "softservo", "run", std::string(SOFTSERVO_SOURCE_DIR) + "/configs/ros/replay_camera.toml",
                     "--clock", "wall", "--out", dir + "/run"},
                    dir + "/host.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the host subscribes, then waits for a frame
  ChildProcess play({"rosbag", "play", "-q", bag_path()}, dir + "/play.log");
  const int rc = host.wait(30.0);
  INFO(host.log());
  CHECK(rc == 1);  // the 2 s replay run times out: it is not a task to finish
  const std::string log = read_text(dir + "/run/log.csv");
  REQUIRE(!log.empty());
  // Marker 2 (s4, s5) followed through the replayed frames: valid, and it
  // moved as it did in the recorded run.
  std::istringstream in(log);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  for (std::stringstream hs(line); std::getline(hs, line, ',');) head.push_back(line);
  const auto col = [&](const std::string& n) {
    return static_cast<std::size_t>(std::find(head.begin(), head.end(), n) - head.begin());
  };
  const std::size_t u = col("s4"), valid = col("valid2");
  REQUIRE(valid < head.size());
  double lo = 1e9, hi = -1e9;
  long rows = 0, valid_rows = 0;
  while (std::getline(in, line)) {
    std::vector<double> v;
    for (std::stringstream ls(line); std::getline(ls, line, ',');) v.push_back(std::atof(line.c_str()));
    if (v.size() != head.size()) continue;
    ++rows;
    if (v[valid] != 1.0) continue;
    ++valid_rows;
    lo = std::min(lo, v[u]), hi = std::max(hi, v[u]);
  }
  MESSAGE("replay: " << valid_rows << " of " << rows << " cycles with marker 2 tracked; its u spans " << hi - lo
                     << " px");
  CHECK(rows > 100);
  CHECK(valid_rows > 0.9 * rows);
  CHECK(hi - lo > 0.5);
}
