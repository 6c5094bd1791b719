// Image stamp → published command, over loopback ROS: softservo-sim-node
// renders and publishes a frame (header stamp = render time), the host's
// ros.camera receives it, lucas_kanade tracks it on the acquisition thread,
// the loop computes u and ros.velocity hands it to its publisher. Per new
// frame used by the loop: robots[0].command_time − camera.stamp of the same
// log row (both wall clock), median and p99. It includes the wait for the
// next control cycle (up to one period, 4 ms).
//
// Beside it, the in-process figure: the same pipeline with the world in the
// host (configs/sim_point_2dof_vision.toml, wall clock), where a frame is
// rendered and tracked in the control cycle that commands from it — its
// latency is that cycle's compute time (summary cycle_time_us).
//
// Prints numbers; asserts nothing.
#include "command_runner.hpp"
#include "ros_harness.hpp"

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

}  // namespace

int main() {
  RosCore& core = shared_core();
  if (!core.ready()) {
    std::printf("bench_ros_latency: roscore did not start: %s\n", core.log().c_str());
    return 1;
  }
  const std::string dir = core.dir();
  ChildProcess node({kBin + "softservo-sim-node", kSrc + "/configs/sim_point_2dof_vision.toml"}, dir + "/node.log");
  for (double end = now_s() + 30; now_s() < end && node.log().find("serving") == std::string::npos;)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const auto ros_run = softservo::testing::run_command(
      kBin + "softservo run " + kSrc + "/configs/ros/sim_point_2dof.toml --clock wall --quiet --out " + dir + "/ros");
  node.stop();
  const auto lat = frame_latencies(read_text(dir + "/ros/log.csv"));
  const auto local_run = softservo::testing::run_command(
      kBin + "softservo run " + kSrc + "/configs/sim_point_2dof_vision.toml --clock wall --quiet --out " + dir +
      "/local");
  const auto local = nlohmann::json::parse(read_text(dir + "/local/summary.json"));
  std::printf("image stamp -> published command (ms)   median    p99    frames\n");
  std::printf("  loopback ROS (sim node + host)       %6.2f  %6.2f   %ld\n", 1e3 * quantile(lat, 0.5),
              1e3 * quantile(lat, 0.99), static_cast<long>(lat.size()));
  std::printf(
      "  in process (world in the loop)       %6.2f  %6.2f   (compute time of every cycle; a frame arrives every"
      " 8th or 9th, so p99 is a frame's render + track + control)\n",
      1e-3 * local["cycle_time_us"]["median"].get<double>(), 1e-3 * local["cycle_time_us"]["p99"].get<double>());
  return 0;
}
