#include "ros_harness.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <chrono>
#include <filesystem>
#include <memory>
#include <thread>

namespace softservo::rostest {

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const std::string& log_path) : log_path_(log_path) {
  ::softservo::ChildOptions o;
  o.out = ::softservo::ChildStream::file;
  o.err = ::softservo::ChildStream::to_stdout;
  o.output_file = log_path;
  o.death_signal = SIGTERM;
  try {
    child_.emplace(::softservo::ChildProcess::spawn(argv, o));
  } catch (const std::exception& e) {
    std::ofstream(log_path) << e.what() << "\n";
  }
}

ChildProcess::~ChildProcess() { stop(); }

void ChildProcess::signal(int sig) {
  if (child_) child_->signal(sig);
}

int ChildProcess::wait(double seconds) {
  if (!child_) return 127;
  if (!child_->poll(seconds)) return -1;
  const auto& e = child_->exit();
  return e.signal != 0 ? 128 + e.signal : e.exit_code;
}

void ChildProcess::stop(double grace) {
  if (!child_ || child_->poll()) return;  // ended: its group was cleared then
  child_->signal(SIGINT);
  if (!child_->poll(grace)) child_->kill();
}

std::string ChildProcess::log() const { return read_text(log_path_); }

namespace {

int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

bool accepts(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(fd);
  return ok;
}

}  // namespace

RosCore::RosCore() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "softservo-ros-XXXXXX").string();
  if (::mkdtemp(tmpl.data()))
    dir_ = tmpl, own_dir_ = true;
  else
    dir_ = std::filesystem::temp_directory_path().string();
  port_ = free_port();
  ::setenv("ROS_MASTER_URI", ("http://127.0.0.1:" + std::to_string(port_)).c_str(), 1);
  ::setenv("ROS_IP", "127.0.0.1", 1);
  ::setenv("ROS_HOME", dir_.c_str(), 1);
  ::unsetenv("ROS_HOSTNAME");
  core_ = new ChildProcess({"roscore", "-p", std::to_string(port_)}, dir_ + "/roscore.log");
  const double end = now_s() + 20.0;
  while (now_s() < end && core_->running() && !accepts(port_))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ready_ = core_->running() && accepts(port_);
}

RosCore::~RosCore() {
  delete core_;  // stops roscore and its children
  std::error_code ec;
  if (own_dir_) std::filesystem::remove_all(dir_, ec);
}

RosCore& shared_core() {
  static RosCore core;
  return core;
}

}  // namespace softservo::rostest
