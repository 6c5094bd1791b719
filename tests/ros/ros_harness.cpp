#include "ros_harness.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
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
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);  // the test died before this line
    const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execvp(args[0], args.data());
    ::_exit(127);
  }
  if (pid_ > 0) ::setpgid(pid_, pid_);  // also here: no race with signal()
}

ChildProcess::~ChildProcess() { stop(); }

bool ChildProcess::running() {
  if (pid_ <= 0) return false;
  int st = 0;
  const pid_t r = ::waitpid(pid_, &st, WNOHANG);
  if (r == pid_) {
    status_ = st;
    ::kill(-pid_, SIGKILL);  // grandchildren of an exited child (roscore's rosmaster)
    pid_ = -1;
    return false;
  }
  return true;
}

void ChildProcess::signal(int sig) {
  if (pid_ > 0) ::kill(-pid_, sig);
}

int ChildProcess::wait(double seconds) {
  const double end = now_s() + seconds;
  while (running()) {
    if (now_s() > end) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (WIFEXITED(status_)) return WEXITSTATUS(status_);
  if (WIFSIGNALED(status_)) return 128 + WTERMSIG(status_);
  return -1;
}

void ChildProcess::stop(double grace) {
  if (pid_ <= 0) return;
  const pid_t group = pid_;
  ::kill(-group, SIGINT);
  if (wait(grace) == -1 && pid_ > 0) {
    ::kill(-group, SIGKILL);
    int st = 0;
    ::waitpid(pid_, &st, 0);
    pid_ = -1;
  }
  ::kill(-group, SIGKILL);  // whatever of the group is left (rosmaster, rosout)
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
