#include "ros_node.hpp"

#include "wall_clock.hpp"

#include <softservo/error.hpp>
#include <softservo/interrupt.hpp>

#include <ros/ros.h>

#include <chrono>
#include <cstdlib>
#include <mutex>
#include <thread>

namespace softservo::ros {

namespace {
std::mutex g_mutex;
bool g_started = false;
::ros::AsyncSpinner* g_spinner = nullptr;

// At exit, before roscpp's own static objects are destroyed (registered
// after they were built, so it runs first): without it a spinner thread
// could lock a destroyed roscpp mutex (boost::lock_error at exit).
void shutdown_node() {
  if (g_spinner) g_spinner->stop();
  if (::ros::isStarted()) ::ros::shutdown();
}
}  // namespace

std::string master_uri() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (!::ros::isInitialized()) {
    const char* env = std::getenv("ROS_MASTER_URI");
    return env ? env : "http://localhost:11311 (ROS's default; ROS_MASTER_URI is not set)";
  }
  return ::ros::master::getURI();
}

void ensure_node(double master_timeout, const char* who) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (!::ros::isInitialized()) {
    int argc = 0;
    ::ros::init(
        argc, nullptr, "softservo",
        ::ros::init_options::NoSigintHandler | ::ros::init_options::AnonymousName | ::ros::init_options::NoRosout);
  }
  ros_common::log_epoch();  // fixed before the first frame or command is logged
  if (g_started) return;
  // ::ros::master::check() answers within its own short XML-RPC timeout;
  // polled so that Ctrl-C is obeyed while the master is awaited.
  ::ros::master::setRetryTimeout(::ros::WallDuration(0.05));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(master_timeout);
  while (!::ros::master::check()) {
    if (stop_requested()) throw Interrupted(std::string(who) + ": interrupted while waiting for the ROS master");
    if (std::chrono::steady_clock::now() > deadline)
      throw Error(std::string(who) + ": no ROS master at " + ::ros::master::getURI() +
                  " (start roscore, or set ROS_MASTER_URI)");
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ::ros::start();
  // Two threads: an image callback (a copy of a frame) never delays a state
  // message. It runs until the process ends (see the header).
  g_spinner = new ::ros::AsyncSpinner(2);
  g_spinner->start();
  std::atexit(shutdown_node);
  g_started = true;
}

}  // namespace softservo::ros
