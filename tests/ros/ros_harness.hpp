// What the `ros` tests need around them: a real roscore of their own on
// 127.0.0.1 with a free port, and child processes (softservo-sim-node, the
// host) that are always stopped — each child runs in its own process group,
// which the destructor ends (SIGINT, then SIGKILL), and gets SIGTERM if the
// test process itself dies (softservo/process.hpp's die_with_parent), so no
// roscore outlives a failed or killed test. No ROS header here.
#pragma once

#include "../text_file.hpp"

#include <softservo/process.hpp>

#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace softservo::rostest {

// A child of the test: softservo/process.hpp's, with its output in a log
// file, SIGTERM when the test dies (roscore then ends rosmaster and rosout),
// and the rest of its group killed when it ends.
class ChildProcess {
 public:
  // Starts argv[0] (PATH searched) with its output in `log_path`. A program
  // that cannot be started is a child that ended with 127, its reason in the log.
  ChildProcess(const std::vector<std::string>& argv, const std::string& log_path);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return child_ ? child_->pid() : -1; }
  bool running() { return child_ && !child_->poll(); }
  void signal(int sig);  // to the child's process group
  // Waits up to `seconds`; the exit code, 128 + signal, or -1 on timeout.
  int wait(double seconds);
  // SIGINT to the group, then SIGKILL after `grace` seconds; reaps it.
  void stop(double grace = 3.0);
  std::string log() const;

 private:
  std::optional<::softservo::ChildProcess> child_;  // empty: it could not be started
  std::string log_path_;
};

// A roscore on 127.0.0.1:<free port>. Sets ROS_MASTER_URI, ROS_IP and
// ROS_HOME (a fresh temporary directory) in this process's environment, so
// the children it starts afterwards, and this process's own node, use it.
class RosCore {
 public:
  RosCore();
  ~RosCore();
  int port() const { return port_; }
  const std::string& dir() const { return dir_; }  // temporary: logs, run outputs
  bool ready() const { return ready_; }
  std::string log() const { return core_ ? core_->log() : ""; }

 private:
  int port_ = 0;
  std::string dir_;
  bool ready_ = false;
  bool own_dir_ = false;  // made here: removed by the destructor
  ChildProcess* core_ = nullptr;
};

// The shared roscore of this test program, started on first use.
RosCore& shared_core();

// Seconds on a monotonic clock.
double now_s();

// The whole file, or "" if absent.
using softservo::testing::read_text;

}  // namespace softservo::rostest
