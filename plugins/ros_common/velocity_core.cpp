#include "velocity_core.hpp"

#include "wall_clock.hpp"

#include <softservo/interrupt.hpp>

#include <cmath>
#include <limits>

namespace softservo::ros_common {

namespace {
double age_s(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

const SettingsSpec<VelocitySettings>& VelocitySettings::spec() {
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
            "(a joint-group / forward velocity controller)");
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
    s.field("watchdog_periods", &S::watchdog_periods)
        .def(std::int64_t{5})
        .range(1, 1000)
        .doc("no command for this many periods while moving: zero velocity is published");
    s.field("max_velocity", &S::max_velocity)
        .def(std::numeric_limits<double>::infinity())
        .above(0.0)
        .unit("x units/s")
        .doc("largest |u_i| published; larger commands are refused (zero sent, fault)");
    s.include(&S::stamps, StampRules::spec());
    return s;
  }();
  return spec;
}

std::string joint_arrays_refusal(std::size_t names, std::size_t positions, std::size_t velocities,
                                 std::size_t efforts) {
  const auto fits = [names](std::size_t n) { return n == names; };
  if (fits(positions) && (velocities == 0 || fits(velocities)) && (efforts == 0 || fits(efforts))) return {};
  return "JointState with " + std::to_string(names) + " names, " + std::to_string(positions) + " positions, " +
         std::to_string(velocities) + " velocities, " + std::to_string(efforts) + " efforts";
}

VelocityCore::Link::~Link() = default;

VelocityCore::VelocityCore(const VelocitySettings& s, double period) : s_(s), period_(period) {
  if (s_.axes.empty()) throw ConfigError("axes", "at least one coordinate is needed");
  const bool cartesian = s_.command_type == "twist" || s_.state_type == "pose";
  try {
    axes_ = parse_axes(s_.axes, cartesian);
  } catch (const std::invalid_argument& e) {
    throw ConfigError("axes",
                      e.what() + std::string(cartesian ? " (twist commands and pose states are Cartesian)" : ""));
  }
  const int n = dof();
  command_size_ = s_.command_size > 0 ? s_.command_size : n;
  if (!s_.command_indices.empty() && static_cast<int>(s_.command_indices.size()) != n)
    throw ConfigError("command_indices", "needs one index per entry of axes (" + std::to_string(n) + ")");
  for (int i = 0; i < n; ++i) {
    const std::int64_t k = s_.command_indices.empty() ? i : s_.command_indices[static_cast<std::size_t>(i)];
    if (k < 0 || k >= command_size_)
      throw ConfigError(s_.command_indices.empty() ? "command_size" : "command_indices",
                        "data index " + std::to_string(k) + " outside 0.." + std::to_string(command_size_ - 1));
    command_indices_.push_back(static_cast<int>(k));
  }
  for (const auto& a : axes_) reads_rotation_ = reads_rotation_ || a.cartesian >= 3;
  x_ = Vector::Zero(n);
  joints_ = Vector::Zero(n);
  slot_ = Vector::Zero(n);
}

VelocityCore::~VelocityCore() { shutdown(); }

void VelocityCore::shutdown() {
  bool at_rest;
  {
    std::lock_guard<std::mutex> lock(slot_mutex_);
    at_rest = rest_sent_;
  }
  // A run that never called stop() (or commanded after it) still leaves the
  // robot at rest; after stop() the zero is not sent twice.
  if (publisher_.joinable() && !at_rest) publish_zero_and_wait();
  {
    std::lock_guard<std::mutex> lock(slot_mutex_);
    quit_ = true;
  }
  slot_cv_.notify_all();
  if (publisher_.joinable()) publisher_.join();
}

void VelocityCore::start(Link& link, const char* who) {
  const auto t0 = Clock::now();
  for (;;) {
    bool ready = link.has_subscriber();
    {
      std::lock_guard<std::mutex> lock(state_mutex_);
      if (!refused_.empty()) throw Error(std::string(who) + ": refused the state: " + refused_);
      ready = ready && have_state_;
    }
    if (ready) break;
    if (stop_requested()) throw Interrupted(std::string(who) + ": interrupted while waiting for the robot");
    if (age_s(t0) > s_.start_timeout) {
      std::lock_guard<std::mutex> lock(state_mutex_);
      throw Error(std::string(who) + ": " +
                  (!have_state_ ? "no valid " + s_.state_type + " state on " + s_.state_topic
                                : "nobody subscribes to " + s_.command_topic) +
                  " within start_timeout (" + std::to_string(s_.start_timeout) + " s)");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  link_ = &link;
  {
    std::lock_guard<std::mutex> lock(slot_mutex_);
    last_command_ = Clock::now();
  }
  publisher_ = std::thread([this] { publisher_loop(); });
}

// ---- state (the transport's receive thread) ----

void VelocityCore::refuse(std::string why) { refused_ = std::move(why) + " on " + s_.state_topic; }

void VelocityCore::accept_state() {
  x_ = joints_;
  last_state_ = Clock::now();
  have_state_ = true;
}

void VelocityCore::deliver_pose(const double position[3], const double orientation[4], const Stamp& stamp) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  if (!refused_.empty()) return;  // the run stops on the first refusal
  for (int k = 0; k < 7; ++k)
    if (const double v = k < 3 ? position[k] : orientation[k - 3]; !std::isfinite(v))
      return refuse(std::string("PoseStamped with a non-finite ") + (k < 3 ? "position" : "orientation"));
  const double norm = std::sqrt(orientation[0] * orientation[0] + orientation[1] * orientation[1] +
                                orientation[2] * orientation[2] + orientation[3] * orientation[3]);
  // Roll, pitch and yaw of anything but a unit quaternion are not the pose's.
  if (reads_rotation_ && std::abs(norm - 1.0) > 1e-2)
    return refuse("PoseStamped orientation of norm " + std::to_string(norm) + " (not a unit quaternion)");
  if (std::string why = stamp_refusal(stamp, wall_now(), s_.stamps); !why.empty()) return refuse(std::move(why));
  double raw[6] = {position[0], position[1], position[2], 0, 0, 0};
  quaternion_to_rpy(orientation[0], orientation[1], orientation[2], orientation[3], raw + 3);
  for (int i = 0; i < dof(); ++i)
    joints_(i) = axes_[static_cast<std::size_t>(i)].sign * raw[axes_[static_cast<std::size_t>(i)].cartesian];
  accept_state();
}

// ---- the loop path: no allocation on the ok path, no throw ----

void VelocityCore::read(VectorRef x) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  x = x_;
}

long VelocityCore::post(VectorCRef v) {
  long seq;
  {
    std::lock_guard<std::mutex> lock(slot_mutex_);
    slot_ = v;
    seq = ++slot_seq_;
    moving_ = !v.isZero(0.0);
    rest_sent_ = rest_sent_ && !moving_;
    last_command_ = Clock::now();
    last_post_wall_ = wall_now();
  }
  slot_cv_.notify_all();  // the publisher thread, and a stop() waiting for its zero
  return seq;
}

Status VelocityCore::command(VectorCRef u) {
  if (!link_) return Status::fault("command() before start()");
  if (u.size() != dof() || !u.allFinite() || u.cwiseAbs().maxCoeff() > s_.max_velocity) {
    post(Vector::Zero(dof()));
    return Status::fault(u.size() != dof() ? "command has the wrong size (zero velocity published)"
                         : !u.allFinite()  ? "non-finite velocity command refused (zero velocity published)"
                                           : "velocity command above max_velocity refused (zero velocity published)");
  }
  double age;
  std::string refused;  // empty (no allocation) while every state was accepted
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    refused = refused_;
    age = age_s(last_state_);
  }
  if (!refused.empty()) {
    post(Vector::Zero(dof()));
    return Status::fault("state refused: " + refused + "; zero velocity published");
  }
  if (age > s_.stale_timeout) {
    post(Vector::Zero(dof()));
    return Status::fault("stale state: nothing on " + s_.state_topic + " for " + std::to_string(age) +
                         " s (stale_timeout " + std::to_string(s_.stale_timeout) + " s); zero velocity published");
  }
  post(u);
  return Status::ok();
}

Status VelocityCore::stop() {
  if (!publisher_.joinable()) return Status::ok();  // start() never finished: nothing was commanded
  if (!publish_zero_and_wait()) return Status::fault("zero velocity could not be published on " + s_.command_topic);
  return Status::ok();
}

bool VelocityCore::publish_zero_and_wait() {
  if (!publisher_.joinable()) return false;
  const long seq = post(Vector::Zero(dof()));
  std::unique_lock<std::mutex> lock(slot_mutex_);
  const bool sent = slot_cv_.wait_for(lock, std::chrono::milliseconds(500), [&] { return published_seq_ >= seq; });
  lock.unlock();
  if (sent) link_->flush();  // the zero leaves the process before the caller may exit
  if (sent) {
    std::lock_guard<std::mutex> relock(slot_mutex_);
    rest_sent_ = slot_seq_ == seq;  // nothing posted since
  }
  return sent;
}

void VelocityCore::log_values(VectorRef out) const {
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    out(0) = have_state_ ? age_s(last_state_) : -1.0;
  }
  std::lock_guard<std::mutex> lock(slot_mutex_);
  out(1) = last_post_wall_ > 0 ? last_post_wall_ - log_epoch() : 0.0;
}

// ---- the publisher thread (may allocate: the middleware's messages) ----

void VelocityCore::publisher_loop() {
  std::vector<double> array(static_cast<std::size_t>(command_size_), 0.0);
  Vector v(dof());
  const auto watchdog = std::chrono::duration<double>(s_.watchdog_periods * period_);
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
    if (s_.command_type == "twist") {
      double c[6] = {0, 0, 0, 0, 0, 0};
      for (int i = 0; i < dof(); ++i)
        c[axes_[static_cast<std::size_t>(i)].cartesian] = axes_[static_cast<std::size_t>(i)].sign * v(i);
      link_->send_twist(c);
    } else {
      std::fill(array.begin(), array.end(), 0.0);
      for (int i = 0; i < dof(); ++i)
        array[static_cast<std::size_t>(command_indices_[static_cast<std::size_t>(i)])] =
            axes_[static_cast<std::size_t>(i)].sign * v(i);
      link_->send_array(array);
    }
    lock.lock();
    published_seq_ = seq;
    slot_cv_.notify_all();
  }
}

}  // namespace softservo::ros_common
