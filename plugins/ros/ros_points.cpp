#include "ros_points.hpp"

#include "ros_node.hpp"

#include <softservo/error.hpp>
#include <softservo/interrupt.hpp>
#include <softservo/settings.hpp>

#include <geometry_msgs/PolygonStamped.h>
#include <ros/ros.h>

#include <cmath>
#include <thread>

namespace softservo::ros_plugins {

namespace {

struct PointsSettings {
  std::string topic;
  int count;
  double timeout, master_timeout;
  static const SettingsSpec<PointsSettings>& spec() {
    using S = PointsSettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.field("topic", &S::topic)
          .def("/softservo/points")
          .doc("geometry_msgs/PolygonStamped topic: point j = (u, v) in px; a non-finite u or v = invalid");
      s.field("count", &S::count)
          .def(std::int64_t{0})
          .range(0, 1000)
          .doc("points expected (0 = as many as the first message has)");
      s.field("timeout", &S::timeout)
          .def(0.5)
          .range_open_closed(0.0, 60.0)
          .unit("s")
          .doc("no message for this long marks every point invalid; also the wait for the first message at init()");
      s.field("master_timeout", &S::master_timeout)
          .def(5.0)
          .range(0.0, 120.0)
          .unit("s")
          .doc("wait at init() for the ROS master (ROS_MASTER_URI)");
      return s;
    }();
    return spec;
  }
};

}  // namespace

struct RosPoints::Link {
  std::unique_ptr<ros::NodeHandle> nh;
  ros::Subscriber sub;
};

std::vector<ParamSpec> RosPoints::params() { return PointsSettings::spec().params(); }

RosPoints::RosPoints(const Context& ctx) {
  const auto c = ctx.params.as<PointsSettings>();
  topic_ = c.topic;
  count_ = c.count;
  timeout_ = c.timeout;
  master_timeout_ = c.master_timeout;
  if (topic_.empty()) throw ConfigError("topic", "a points topic is needed");
}

RosPoints::~RosPoints() {
  if (link_) link_->sub.shutdown();
}

void RosPoints::deliver(const std::vector<double>& uv) {
  std::lock_guard<std::mutex> lock(mutex_);
  latest_ = uv;
  ++latest_seq_;
  last_msg_ = std::chrono::steady_clock::now();
}

void RosPoints::init(const Frame*, const TrackContext&, PointSet& s) {
  ensure_node(master_timeout_, "ros.points");
  link_ = std::make_unique<Link>();
  link_->nh = std::make_unique<ros::NodeHandle>();
  link_->sub = link_->nh->subscribe<geometry_msgs::PolygonStamped>(
      topic_, 4,
      [this](const geometry_msgs::PolygonStamped::ConstPtr& m) {
        std::vector<double> uv;
        uv.reserve(2 * m->polygon.points.size());
        for (const auto& p : m->polygon.points) {
          uv.push_back(p.x);
          uv.push_back(p.y);
        }
        deliver(uv);
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (latest_seq_ > 0) {
        const int k = static_cast<int>(latest_.size() / 2);
        if (count_ > 0 && k != count_)
          throw Error("ros.points: " + topic_ + " has " + std::to_string(k) +
                      " points, count = " + std::to_string(count_));
        if (count_ == 0) count_ = k;
        if (count_ == 0) throw Error("ros.points: the first message on " + topic_ + " has no points");
        break;
      }
    }
    if (stop_requested()) throw Interrupted("ros.points: interrupted while waiting for the first points");
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout_)
      throw Error("ros.points: no message on " + topic_ + " within timeout (" + std::to_string(timeout_) + " s)");
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  s.resize(count_);
  track(nullptr, TrackContext{0.0, empty_vector()}, s);
}

void RosPoints::track(const Frame*, const TrackContext&, PointSet& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  const bool fresh = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_msg_).count() <= timeout_;
  const bool sized = static_cast<int>(latest_.size()) == 2 * s.size();
  for (int j = 0; j < s.size(); ++j) {
    const auto J = static_cast<std::size_t>(j);
    const bool ok = fresh && sized && std::isfinite(latest_[2 * J]) && std::isfinite(latest_[2 * J + 1]);
    s.valid[J] = ok ? 1 : 0;
    if (ok) {
      s.uv(2 * j) = latest_[2 * J];
      s.uv(2 * j + 1) = latest_[2 * J + 1];
    }
  }
}

}  // namespace softservo::ros_plugins
