// softservo-ros-telemetry RUN_DIR [--ns NS] [--rate HZ]
//
// Publishes a run's telemetry as ROS topics while it goes on, for rqt_plot
// and rostopic: it follows RUN_DIR/log.csv as the host writes it (the
// host's writer thread appends at least every 20 ms) and RUN_DIR/summary.json
// for the end. It is a separate process because the host has no component
// kind that sees η, Δη, Â and H each cycle (plugins see only their own
// inputs); it needs no change of the host and cannot slow its loop.
//
// Topics (NS default /softservo/telemetry), at most --rate Hz (default 50):
//   NS/eta, NS/err (Δη), NS/u, NS/x, NS/p   std_msgs/Float64MultiArray
//   NS/A      std_msgs/Float64MultiArray, row-major m×m, layout dims rows, cols
//   NS/H      std_msgs/Float64
//   NS/t      std_msgs/Float64 (loop time, s)
//   NS/state  std_msgs/String, latched: waiting, exploring, servoing,
//             holding, then the summary's stop_reason (converged, timeout,
//             interrupted, fault: ...), after which the program exits.
// Only a log written since it started (or within the last 2 s) is followed,
// so an old run in RUN_DIR is not replayed as if it were live.
#include "csv_tail.hpp"

#include <ros/ros.h>
#include <std_msgs/Float64.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_msgs/String.h>

#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

namespace {

using softservo::telemetry::CsvTail;

volatile std::sig_atomic_t g_quit = 0;
extern "C" void on_signal(int) { g_quit = 1; }

double mtime(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return -1;
  return static_cast<double>(st.st_mtim.tv_sec) + 1e-9 * static_cast<double>(st.st_mtim.tv_nsec);
}

double wall_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// "stop_reason" of a summary.json, or "" (a few lines of string search: the
// summary's format is a contract, docs/architecture.md).
std::string stop_reason(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string s = ss.str();
  const std::string key = "\"stop_reason\"";
  auto k = s.find(key);
  if (k == std::string::npos) return "";
  k = s.find('"', s.find(':', k) + 1);
  const auto e = s.find('"', k + 1);
  return k == std::string::npos || e == std::string::npos ? "" : s.substr(k + 1, e - k - 1);
}

// The columns of one vector signal: prefix0, prefix1, ... in the header.
std::vector<int> columns(const CsvTail& csv, const std::string& prefix) {
  std::vector<int> out;
  for (int i = 0;; ++i) {
    const int c = csv.column(prefix + std::to_string(i));
    if (c < 0) break;
    out.push_back(c);
  }
  return out;
}

struct Signal {
  std::vector<int> cols;
  ros::Publisher pub;
};

int usage(const char* why) {
  std::cerr << "error: " << why << "\nusage: softservo-ros-telemetry RUN_DIR [--ns NS] [--rate HZ]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "softservo_telemetry", ros::init_options::NoSigintHandler | ros::init_options::AnonymousName);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::string dir, ns = "/softservo/telemetry";
  double rate = 50.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--ns" && i + 1 < argc) {
      ns = argv[++i];
    } else if (a == "--rate" && i + 1 < argc) {
      rate = std::atof(argv[++i]);
    } else if (a.rfind("--", 0) == 0) {
      return usage(("unknown option " + a).c_str());
    } else if (dir.empty()) {
      dir = a;
    } else {
      return usage("one RUN_DIR only");
    }
  }
  if (dir.empty()) return usage("RUN_DIR is missing");
  if (!(rate > 0)) return usage("--rate must be > 0");
  if (!ros::master::check()) {
    std::cerr << "error: softservo-ros-telemetry: no ROS master at " << ros::master::getURI() << "\n";
    return 2;
  }
  ros::NodeHandle nh;
  ros::Publisher state = nh.advertise<std_msgs::String>(ns + "/state", 1, /*latch=*/true);
  ros::Publisher H = nh.advertise<std_msgs::Float64>(ns + "/H", 10);
  ros::Publisher T = nh.advertise<std_msgs::Float64>(ns + "/t", 10);
  std::map<std::string, Signal> signals;
  for (const char* name : {"eta", "err", "u", "x", "p", "A"})
    signals[name].pub = nh.advertise<std_msgs::Float64MultiArray>(ns + "/" + name, 10);
  auto say = [&](const std::string& s) {
    std_msgs::String m;
    m.data = s;
    state.publish(m);
  };
  say("waiting");

  const double started = wall_now();
  const std::string log_path = dir + "/log.csv", summary_path = dir + "/summary.json";
  const double old_summary = mtime(summary_path);
  CsvTail csv(log_path);
  int col_t = -1, col_H = -1, col_phase = -1;
  double last_pub = -1e9;
  std::string last_state = "waiting";
  while (!g_quit && ros::ok()) {
    if (!csv.header().empty() || (mtime(log_path) >= started - 2.0 && csv.open())) {
      std::vector<double> newest;
      csv.poll([&](const std::vector<double>& row) { newest = row; });
      if (col_t < 0 && !csv.header().empty()) {
        col_t = csv.column("t"), col_H = csv.column("H"), col_phase = csv.column("phase");
        for (auto& [name, sig] : signals) sig.cols = columns(csv, name);
        // Â's columns are A00, A01, ... (row, column), not A0, A1, ...
        signals["A"].cols.clear();
        for (int c = 0; c < static_cast<int>(csv.header().size()); ++c)
          if (csv.header()[c].size() >= 3 && csv.header()[c][0] == 'A' && std::isdigit(csv.header()[c][1]))
            signals["A"].cols.push_back(c);
      }
      const double now = wall_now();
      if (!newest.empty() && now - last_pub >= 1.0 / rate) {
        last_pub = now;
        auto at = [&](int c) { return c >= 0 && c < static_cast<int>(newest.size()) ? newest[c] : 0.0; };
        for (auto& [name, sig] : signals) {
          std_msgs::Float64MultiArray m;
          for (int c : sig.cols) m.data.push_back(at(c));
          if (name == "A") {
            const auto n = static_cast<unsigned>(std::lround(std::sqrt(static_cast<double>(m.data.size()))));
            m.layout.dim.resize(2);
            m.layout.dim[0].label = "rows", m.layout.dim[0].size = n, m.layout.dim[0].stride = n * n;
            m.layout.dim[1].label = "cols", m.layout.dim[1].size = n, m.layout.dim[1].stride = n;
          }
          sig.pub.publish(m);
        }
        std_msgs::Float64 h, t;
        h.data = at(col_H), t.data = at(col_t);
        H.publish(h), T.publish(t);
        const int phase = static_cast<int>(at(col_phase));
        const std::string s = phase == 0 ? "exploring" : phase == 2 ? "holding" : "servoing";
        if (s != last_state) say(last_state = s);
      }
    }
    if (const double m = mtime(summary_path); m > old_summary && m >= started - 2.0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the summary is written whole; let it land
      const std::string reason = stop_reason(summary_path);
      if (!reason.empty()) {
        say(reason);
        std::cout << "softservo-ros-telemetry: run ended: " << reason << std::endl;
        std::this_thread::sleep_for(std::chrono::milliseconds(300));  // latched: let subscribers get it
        break;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ros::shutdown();
  return 0;
}
