#include "ros_velocity.hpp"

#include "ros_node.hpp"

#include <softservo/error.hpp>
#include <softservo/interrupt.hpp>
#include <softservo/settings.hpp>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>

#include <cmath>
#include <limits>

namespace softservo::ros_plugins {

namespace {

struct VelocitySettings {
  std::string command_topic, command_type, state_topic, state_type, frame_id;
  Strings axes;
  Ints command_indices;
  int command_size;
  double stale_timeout, start_timeout, master_timeout, max_velocity;
  int watchdog_periods;

  static const SettingsSpec<VelocitySettings>& spec() {
    using S = VelocitySettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.field("command_topic", &S::command_topic)
          .def("/softservo/cmd_vel")
          .doc("topic the velocity commands are published on");
      s.field("command_type", &S::command_type)
          .def("twist")
          .one_of({"twist", "float64_array"})
          .doc(
              "twist: geometry_msgs/TwistStamped (Cartesian); float64_array: std_msgs/Float64MultiArray "
              "(a ros_control joint-group velocity controller)");
      s.field("state_topic", &S::state_topic).def("/softservo/pose").doc("topic the robot state x is read from");
      s.field("state_type", &S::state_type)
          .def("pose")
          .one_of({"pose", "joint_state"})
          .doc("pose: geometry_msgs/PoseStamped; joint_state: sensor_msgs/JointState (positions by joint name)");
      s.field("axes", &S::axes)
          .def(Strings{"x", "y"})
          .doc(
              "one entry per task coordinate, '-' prefix flips the sign: x y z rx ry rz for twist/pose, "
              "joint names for joint_state (docs/ros.md)");
      s.field("command_indices", &S::command_indices)
          .def(Ints{})
          .range(0, 63)
          .doc("float64_array: the data index of each coordinate (default 0, 1, ...)");
      s.field("command_size", &S::command_size)
          .def(std::int64_t{0})
          .range(0, 64)
          .doc("float64_array: length of data (0 = the number of coordinates); the other entries are sent as 0");
      s.field("frame_id", &S::frame_id).def("").doc("twist: header.frame_id of the commands");
      s.field("stale_timeout", &S::stale_timeout)
          .def(0.2)
          .range_open_closed(0.0, 10.0)
          .unit("s")
          .doc("no state for this long is a fault: zero velocity published, the run stops");
      s.field("start_timeout", &S::start_timeout)
          .def(5.0)
          .range_open_closed(0.0, 120.0)
          .unit("s")
          .doc("wait at start() for the first state and for a subscriber of the commands");
      s.field("master_timeout", &S::master_timeout)
          .def(5.0)
          .range(0.0, 120.0)
          .unit("s")
          .doc("wait at start() for the ROS master (ROS_MASTER_URI)");
      s.field("watchdog_periods", &S::watchdog_periods)
          .def(std::int64_t{5})
          .range(1, 1000)
          .doc("no command for this many periods while moving: zero velocity is published");
      s.field("max_velocity", &S::max_velocity)
          .def(std::numeric_limits<double>::infinity())
          .above(0.0)
          .unit("x units/s")
          .doc("largest |u_i| published; larger commands are refused (zero sent, fault)");
      return s;
    }();
    return spec;
  }
};

double age_s(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

struct RosVelocityRobot::Link {
  std::unique_ptr<ros::NodeHandle> nh;
  ros::Publisher pub;
  ros::Subscriber sub;
};

std::vector<ParamSpec> RosVelocityRobot::params() { return VelocitySettings::spec().params(); }

RosVelocityRobot::RosVelocityRobot(const Context& ctx) : period_(ctx.period) {
  const auto c = ctx.params.as<VelocitySettings>();
  command_topic_ = c.command_topic;
  command_type_ = c.command_type;
  state_topic_ = c.state_topic;
  state_type_ = c.state_type;
  frame_id_ = c.frame_id;
  stale_timeout_ = c.stale_timeout;
  start_timeout_ = c.start_timeout;
  master_timeout_ = c.master_timeout;
  max_velocity_ = c.max_velocity;
  watchdog_periods_ = c.watchdog_periods;
  if (c.axes.empty()) throw ConfigError("axes", "at least one coordinate is needed");
  const bool cartesian = command_type_ == "twist" || state_type_ == "pose";
  try {
    axes_ = parse_axes(c.axes, cartesian);
  } catch (const std::invalid_argument& e) {
    throw ConfigError("axes",
                      e.what() + std::string(cartesian ? " (twist commands and pose states are Cartesian)" : ""));
  }
  const int n = dof();
  command_size_ = c.command_size > 0 ? c.command_size : n;
  if (!c.command_indices.empty() && static_cast<int>(c.command_indices.size()) != n)
    throw ConfigError("command_indices", "needs one index per entry of axes (" + std::to_string(n) + ")");
  for (int i = 0; i < n; ++i) {
    const std::int64_t k = c.command_indices.empty() ? i : c.command_indices[static_cast<std::size_t>(i)];
    if (k < 0 || k >= command_size_)
      throw ConfigError(c.command_indices.empty() ? "command_size" : "command_indices",
                        "data index " + std::to_string(k) + " outside 0.." + std::to_string(command_size_ - 1));
    command_indices_.push_back(static_cast<int>(k));
  }
  x_ = Vector::Zero(n);
  slot_ = Vector::Zero(n);
}

RosVelocityRobot::~RosVelocityRobot() {
  if (publisher_.joinable()) {
    publish_zero_and_wait();  // a run that never called stop() still leaves the robot at rest
  }
  if (link_) link_->sub.shutdown();
  {
    std::lock_guard<std::mutex> lock(slot_mutex_);
    quit_ = true;
  }
  slot_cv_.notify_all();
  if (publisher_.joinable()) publisher_.join();
}

void RosVelocityRobot::start() {
  ensure_node(master_timeout_, "ros.velocity");
  link_ = std::make_unique<Link>();
  link_->nh = std::make_unique<ros::NodeHandle>();
  if (command_type_ == "twist")
    link_->pub = link_->nh->advertise<geometry_msgs::TwistStamped>(command_topic_, 4);
  else
    link_->pub = link_->nh->advertise<std_msgs::Float64MultiArray>(command_topic_, 4);
  if (state_type_ == "pose") {
    link_->sub = link_->nh->subscribe<geometry_msgs::PoseStamped>(
        state_topic_, 4,
        [this](const geometry_msgs::PoseStamped::ConstPtr& m) {
          double raw[6] = {m->pose.position.x, m->pose.position.y, m->pose.position.z, 0, 0, 0};
          const auto& q = m->pose.orientation;
          quaternion_to_rpy(q.x, q.y, q.z, q.w, raw + 3);
          deliver_cartesian(raw);
        },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  } else {
    link_->sub = link_->nh->subscribe<sensor_msgs::JointState>(
        state_topic_, 4, [this](const sensor_msgs::JointState::ConstPtr& m) { deliver_joints(m->name, m->position); },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  }
  const auto t0 = Clock::now();
  for (;;) {
    bool ready = link_->pub.getNumSubscribers() > 0;
    {
      std::lock_guard<std::mutex> lock(state_mutex_);
      ready = ready && have_state_;
    }
    if (ready) break;
    if (stop_requested()) throw Interrupted("ros.velocity: interrupted while waiting for the robot");
    if (age_s(t0) > start_timeout_) {
      std::lock_guard<std::mutex> lock(state_mutex_);
      throw Error("ros.velocity: " +
                  std::string(!have_state_ ? "no valid " + state_type_ + " state on " + state_topic_
                                           : "nobody subscribes to " + command_topic_) +
                  " within start_timeout (" + std::to_string(start_timeout_) + " s)");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  last_command_ = Clock::now();
  publisher_ = std::thread([this] { publisher_loop(); });
}

// ---- state (spinner thread) ----

void RosVelocityRobot::deliver_cartesian(const double raw[6]) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  for (int i = 0; i < dof(); ++i)
    x_(i) = axes_[static_cast<std::size_t>(i)].sign * raw[axes_[static_cast<std::size_t>(i)].cartesian];
  if (!x_.allFinite()) return;  // never a NaN into the loop: the state goes stale instead
  last_state_ = Clock::now();
  have_state_ = true;
}

void RosVelocityRobot::deliver_joints(const std::vector<std::string>& names, const std::vector<double>& positions) {
  Vector x(dof());
  for (int i = 0; i < dof(); ++i) {
    const auto& a = axes_[static_cast<std::size_t>(i)];
    std::size_t k = 0;
    while (k < names.size() && names[k] != a.name) ++k;
    if (k >= names.size() || k >= positions.size() || !std::isfinite(positions[k])) return;  // incomplete: ignored
    x(i) = a.sign * positions[k];
  }
  std::lock_guard<std::mutex> lock(state_mutex_);
  x_ = x;
  last_state_ = Clock::now();
  have_state_ = true;
}

// ---- the loop path: no allocation on the ok path, no throw ----

void RosVelocityRobot::read(VectorRef x) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  x = x_;
}

long RosVelocityRobot::post(VectorCRef v) {
  long seq;
  {
    std::lock_guard<std::mutex> lock(slot_mutex_);
    slot_ = v;
    seq = ++slot_seq_;
    moving_ = !v.isZero(0.0);
    last_command_ = Clock::now();
    last_post_wall_ = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  }
  slot_cv_.notify_all();  // the publisher thread, and a stop() waiting for its zero
  return seq;
}

Status RosVelocityRobot::command(VectorCRef u, double /*dt*/) {
  if (!link_) return Status::fault("ros.velocity: command() before start()");
  if (u.size() != dof() || !u.allFinite() || u.cwiseAbs().maxCoeff() > max_velocity_) {
    post(Vector::Zero(dof()));
    return Status::fault(u.size() != dof() ? "command has the wrong size (zero velocity published)"
                         : !u.allFinite()  ? "non-finite velocity command refused (zero velocity published)"
                                           : "velocity command above max_velocity refused (zero velocity published)");
  }
  double age;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    age = age_s(last_state_);
  }
  if (age > stale_timeout_) {
    post(Vector::Zero(dof()));
    return Status::fault("stale state: nothing on " + state_topic_ + " for " + std::to_string(age) +
                         " s (stale_timeout " + std::to_string(stale_timeout_) + " s); zero velocity published");
  }
  post(u);
  return Status::ok();
}

Status RosVelocityRobot::stop() {
  if (!publisher_.joinable()) return Status::ok();  // start() never finished: nothing was commanded
  if (!publish_zero_and_wait()) return Status::fault("zero velocity could not be published on " + command_topic_);
  return Status::ok();
}

bool RosVelocityRobot::publish_zero_and_wait() {
  if (!publisher_.joinable()) return false;
  const long seq = post(Vector::Zero(dof()));
  std::unique_lock<std::mutex> lock(slot_mutex_);
  const bool sent = slot_cv_.wait_for(lock, std::chrono::milliseconds(500), [&] { return published_seq_ >= seq; });
  lock.unlock();
  // roscpp writes to each subscriber's socket from its own thread: give the
  // zero a moment to leave the process before the caller may exit.
  if (sent && link_->pub.getNumSubscribers() > 0) std::this_thread::sleep_for(std::chrono::milliseconds(30));
  return sent;
}

void RosVelocityRobot::log_values(VectorRef out) const {
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    out(0) = have_state_ ? age_s(last_state_) : -1.0;
  }
  std::lock_guard<std::mutex> lock(slot_mutex_);
  out(1) = last_post_wall_ > 0 ? last_post_wall_ - log_epoch() : 0.0;
}

// ---- the publisher thread (allocates: roscpp messages) ----

void RosVelocityRobot::publisher_loop() {
  geometry_msgs::TwistStamped twist;
  twist.header.frame_id = frame_id_;
  std_msgs::Float64MultiArray array;
  Vector v(dof());
  const auto watchdog = std::chrono::duration<double>(watchdog_periods_ * period_);
  std::unique_lock<std::mutex> lock(slot_mutex_);
  while (!quit_) {
    slot_cv_.wait_for(lock, std::chrono::duration<double>(period_),
                      [&] { return quit_ || slot_seq_ != published_seq_; });
    if (slot_seq_ == published_seq_) {
      if (moving_ && Clock::now() - last_command_ > watchdog) {  // a hung host: bring the robot to rest
        slot_.setZero();
        moving_ = false;
        ++slot_seq_;
        watchdog_trips_.fetch_add(1);
      }
      continue;
    }
    v = slot_;
    const long seq = slot_seq_;
    lock.unlock();
    if (command_type_ == "twist") {
      double c[6] = {0, 0, 0, 0, 0, 0};
      for (int i = 0; i < dof(); ++i)
        c[axes_[static_cast<std::size_t>(i)].cartesian] = axes_[static_cast<std::size_t>(i)].sign * v(i);
      twist.header.stamp = ros::Time::now();
      twist.twist.linear.x = c[0], twist.twist.linear.y = c[1], twist.twist.linear.z = c[2];
      twist.twist.angular.x = c[3], twist.twist.angular.y = c[4], twist.twist.angular.z = c[5];
      link_->pub.publish(twist);
    } else {
      array.data.assign(static_cast<std::size_t>(command_size_), 0.0);
      for (int i = 0; i < dof(); ++i)
        array.data[static_cast<std::size_t>(command_indices_[static_cast<std::size_t>(i)])] =
            axes_[static_cast<std::size_t>(i)].sign * v(i);
      link_->pub.publish(array);
    }
    lock.lock();
    published_seq_ = seq;
    slot_cv_.notify_all();
  }
}

}  // namespace softservo::ros_plugins
