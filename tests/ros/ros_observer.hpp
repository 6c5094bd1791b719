// The test program's own ROS side: publishers standing in for a camera
// driver, a robot state and a perception node, and a recorder of the
// commands a robot driver publishes. Uses the node ros_node.hpp starts (one
// per process). Includes ROS: C++17 translation units only.
#pragma once

#include "ros_harness.hpp"
#include "ros_node.hpp"

#include <geometry_msgs/TwistStamped.h>
#include <ros/ros.h>
#include <std_msgs/Float64MultiArray.h>

#include <mutex>
#include <thread>
#include <vector>

namespace softservo::rostest {

// Every message seen on a command topic: its receive time and values
// (TwistStamped: linear xyz, angular xyz; Float64MultiArray: data).
class CommandRecorder {
 public:
  struct Seen {
    double t;
    std::vector<double> v;
    bool zero() const {
      for (double x : v)
        if (x != 0.0) return false;
      return true;
    }
  };
  CommandRecorder(const std::string& topic, bool twist) {
    softservo::ros::ensure_node(10.0, "test");
    ::ros::NodeHandle nh;
    if (twist)
      sub_ =
          nh.subscribe<geometry_msgs::TwistStamped>(topic, 100, [this](const geometry_msgs::TwistStamped::ConstPtr& m) {
            add({m->twist.linear.x, m->twist.linear.y, m->twist.linear.z, m->twist.angular.x, m->twist.angular.y,
                 m->twist.angular.z});
          });
    else
      sub_ = nh.subscribe<std_msgs::Float64MultiArray>(
          topic, 100, [this](const std_msgs::Float64MultiArray::ConstPtr& m) { add(m->data); });
  }
  std::vector<Seen> seen() {
    std::lock_guard<std::mutex> lock(mutex_);
    return seen_;
  }
  bool connected() const { return sub_.getNumPublishers() > 0; }
  // Waits until `pred(seen)` holds or `seconds` pass.
  template <class Pred>
  bool wait_for(double seconds, Pred pred) {
    const double end = now_s() + seconds;
    while (now_s() < end) {
      if (pred(seen())) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return pred(seen());
  }

 private:
  void add(std::vector<double> v) {
    std::lock_guard<std::mutex> lock(mutex_);
    seen_.push_back({now_s(), std::move(v)});
  }
  ::ros::Subscriber sub_;
  std::mutex mutex_;
  std::vector<Seen> seen_;
};

}  // namespace softservo::rostest
