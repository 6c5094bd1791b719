// Image stamp → published command, over loopback ROS 1 and ROS 2:
// softservo-sim-node (ROS 1) or softservo-sim-node2 (ROS 2 on Cyclone DDS)
// renders and publishes a frame (header stamp = render time), the host's
// ros.camera / ros2.camera receives it, lucas_kanade tracks it on the
// acquisition thread, the loop computes u and ros.velocity / ros2.velocity
// hands it to its publisher. Per new frame used by the loop:
// robots[0].command_time − camera.stamp of the same log row (both wall
// clock), median and p99. It includes the wait for the next control cycle
// (up to one period, 4 ms). The ROS 2 cell runs on a DDS domain of its own,
// bound to loopback (tests/ros2/dds_harness.hpp).
//
// Beside it, the in-process figure: the same pipeline with the world in the
// host (configs/sim_point_2dof_vision.toml, wall clock), where a frame is
// rendered and tracked in the control cycle that commands from it — its
// latency is that cycle's compute time (summary cycle_time_us).
//
// Prints numbers; asserts nothing.
#include "command_runner.hpp"
#include "ros_harness.hpp"
#if SOFTSERVO_BENCH_ROS2
#include "dds_harness.hpp"
#endif

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <thread>

using namespace softservo::rostest;

namespace {

const std::string kBin = std::string(SOFTSERVO_BINARY_DIR) + "/bin/";
const std::string kSrc = SOFTSERVO_SOURCE_DIR;

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

std::vector<double> frame_latencies(const std::string& log) {
  std::istringstream in(log);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  for (std::stringstream hs(line); std::getline(hs, line, ',');) head.push_back(line);
  auto col = [&](const char* n) {
    return static_cast<std::size_t>(std::find(head.begin(), head.end(), n) - head.begin());
  };
  const std::size_t stamp = col("camera.stamp"), sent = col("robots[0].command_time");
  std::vector<double> out;
  double last_stamp = 0.0;
  while (std::getline(in, line)) {
    std::vector<double> v;
    for (std::stringstream ls(line); std::getline(ls, line, ',');) v.push_back(std::strtod(line.c_str(), nullptr));
    if (v.size() != head.size() || stamp >= v.size() || sent >= v.size()) continue;
    if (v[stamp] != last_stamp && last_stamp != 0.0 && v[sent] > 0) out.push_back(v[sent] - v[stamp]);
    last_stamp = v[stamp];
  }
  return out;
}

// The cell's latencies: the node serving the vision task, the host's run
// of `host_config`; empty when the node did not start.
std::vector<double> cell_latencies(const std::string& node, const std::string& host_config, const std::string& out) {
  ChildProcess n({kBin + node, kSrc + "/configs/sim_point_2dof_vision.toml"}, out + "-node.log");
  for (double end = now_s() + 30; now_s() < end && n.log().find("serving") == std::string::npos;)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (n.log().find("serving") == std::string::npos) return {};
  softservo::testing::run_command(kBin + "softservo run " + kSrc + host_config +
                                  " --clock wall --quiet --force --out " + out);
  n.stop();
  return frame_latencies(read_text(out + "/log.csv"));
}

void row(const char* what, const std::vector<double>& lat) {
  if (lat.empty()) {
    std::printf("  %-36s   (did not run)\n", what);
    return;
  }
  std::printf("  %-36s %6.2f  %6.2f   %ld\n", what, 1e3 * quantile(lat, 0.5), 1e3 * quantile(lat, 0.99),
              static_cast<long>(lat.size()));
}

}  // namespace

int main() {
  std::string dir;
  std::vector<double> ros1, ros2;
#if SOFTSERVO_BENCH_ROS1
  RosCore& core = shared_core();
  if (core.ready())
    ros1 = cell_latencies("softservo-sim-node", "/configs/ros/sim_point_2dof.toml", core.dir() + "/ros");
  else
    std::printf("bench_ros_latency: roscore did not start: %s\n", core.log().c_str());
  dir = core.dir();
#endif
#if SOFTSERVO_BENCH_ROS2
  const auto& domain = softservo::ros2test::domain();
  ros2 = cell_latencies("softservo-sim-node2", "/configs/ros2/sim_point_2dof.toml", domain.dir() + "/ros2");
  if (dir.empty()) dir = domain.dir();
#endif
  const auto local_run = softservo::testing::run_command(kBin + "softservo run " + kSrc +
                                                         "/configs/sim_point_2dof_vision.toml --clock wall --quiet "
                                                         "--force --out " +
                                                         dir + "/local");
  const auto local = nlohmann::json::parse(read_text(dir + "/local/summary.json"));
  std::printf("image stamp -> published command (ms)   median    p99    frames\n");
#if SOFTSERVO_BENCH_ROS1
  row("loopback ROS 1 (sim node + host)", ros1);
#endif
#if SOFTSERVO_BENCH_ROS2
  row("loopback ROS 2 / Cyclone DDS", ros2);
#endif
  std::printf(
      "  in process (world in the loop)       %6.2f  %6.2f   (compute time of every cycle; a frame arrives every"
      " 8th or 9th, so p99 is a frame's render + track + control)\n",
      1e-3 * local["cycle_time_us"]["median"].get<double>(), 1e-3 * local["cycle_time_us"]["p99"].get<double>());
  return 0;
}
