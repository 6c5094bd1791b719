// What `ros.velocity` and `ros2.velocity` share: their keys, the axis
// mapping and every safety rule, so a robot behaves the same over ROS 1 and
// ROS 2. Each family supplies only a Link: how one command is published and
// whether anybody subscribes to it.
//
//   * command_type = "twist": geometry_msgs/TwistStamped, a Cartesian
//     velocity interface (a servo node, a mobile base, a sim);
//     "float64_array": std_msgs/Float64MultiArray, the command topic of a
//     ros_control / ros2_control joint-group (forward) velocity controller;
//   * the state x from geometry_msgs/PoseStamped ("pose") or
//     sensor_msgs/JointState ("joint_state"); `axes` maps each task
//     coordinate onto the messages (axis_mapping.hpp).
//
// Safety:
//   * start() waits for the first state and a subscriber (start_timeout),
//     polling the host's stop request (Ctrl-C obeyed before the first cycle);
//   * a state older than stale_timeout makes command() a fault — zero
//     velocity published, never the command: the host stops the run;
//   * so does a state message that is refused: a non-finite position or
//     orientation, an orientation that is not a unit quaternion (when a
//     rotational axis is read), JointState arrays of different lengths, a
//     non-finite position of a joint in `axes`, a stamp that breaks a rule
//     of input_rules.hpp. The first refusal is kept (the run stops on it);
//     a JointState that lacks a joint of `axes` is not malformed (several
//     publishers may share the topic): it is ignored, and the state goes
//     stale if no complete one comes;
//   * non-finite or over-limit commands are refused: zero published, fault;
//   * stop() — every end of a run: converged, timeout, fault, SIGINT,
//     SIGTERM (the host's handler stops the loop, which calls stop()) —
//     publishes zero velocity and waits until it has left the process;
//   * a watchdog publishes zero when command() has not been called for
//     watchdog_periods periods while moving (a hung host): a velocity
//     controller keeps its last command otherwise.
// command() only hands u to a publisher thread (a fixed-size slot), so the
// control thread neither allocates nor waits on the middleware.
#pragma once

#include "axis_mapping.hpp"
#include "input_rules.hpp"
#include "wall_clock.hpp"

#include <softservo/component.hpp>
#include <softservo/error.hpp>
#include <softservo/settings.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace softservo::ros_common {

// "" when a JointState's arrays fit its names (positions one per name,
// velocities and efforts one per name or none), else why not.
std::string joint_arrays_refusal(std::size_t names, std::size_t positions, std::size_t velocities, std::size_t efforts);

struct VelocitySettings {
  std::string command_topic, command_type, state_topic, state_type, frame_id;
  Strings axes;
  Ints command_indices;
  int command_size = 0;
  double stale_timeout = 0.2, start_timeout = 5.0, max_velocity = 0.0;
  int watchdog_periods = 5;
  StampRules stamps;
  static const SettingsSpec<VelocitySettings>& spec();
};

class VelocityCore {
 public:
  // The family's transport, called from the publisher thread only.
  class Link {
   public:
    virtual ~Link();
    // geometry_msgs/TwistStamped: linear x y z, angular x y z.
    virtual void send_twist(const double twist[6]) = 0;
    // std_msgs/Float64MultiArray with these data.
    virtual void send_array(const std::vector<double>& data) = 0;
    virtual bool has_subscriber() = 0;
    // After stop()'s zero was published: until it has left the process
    // (bounded, a fraction of a second).
    virtual void flush() = 0;
  };

  // Throws ConfigError naming the key (axes, command_indices, command_size).
  VelocityCore(const VelocitySettings& s, double period);
  ~VelocityCore();  // shutdown() if the owner did not

  int dof() const { return static_cast<int>(axes_.size()); }
  const VelocitySettings& settings() const { return s_; }
  double max_velocity() const { return s_.max_velocity; }

  // Robot::start, after the family subscribed to the state: waits for the
  // first state and a subscriber of the commands, then starts publishing
  // through `link` (which must outlive shutdown()). Error naming `who` and
  // the topic, or Interrupted.
  void start(Link& link, const char* who);
  // Publishes zero if anything was ever commanded, stops the publisher
  // thread; the family calls it before its link goes.
  void shutdown();

  // The state subscription (any thread), with the message's header stamp:
  // a geometry_msgs/PoseStamped's position and orientation (x y z w), or a
  // sensor_msgs/JointState's names, positions, and the lengths of its
  // velocity and effort arrays. A malformed one is refused (above); one
  // lacking a joint of `axes` is ignored.
  void deliver_pose(const double position[3], const double orientation[4], const Stamp& stamp);
  template <class NameAt>  // NameAt(k) -> something comparable with std::string
  void deliver_joints(std::size_t names, NameAt name_at, const double* positions, std::size_t count,
                      std::size_t velocities, std::size_t efforts, const Stamp& stamp);

  // [loop] Robot::read / command / log_values; stop() blocks briefly.
  void read(VectorRef x);
  Status command(VectorCRef u);
  Status stop();
  // state_age: s since the newest state; command_time: the wall clock (s
  // after log_epoch()) at which this cycle's command was handed over.
  static std::vector<std::string> log_columns() { return {"state_age", "command_time"}; }
  void log_values(VectorRef out) const;

 private:
  using Clock = std::chrono::steady_clock;
  long post(VectorCRef v);
  void publisher_loop();
  bool publish_zero_and_wait();
  // Under state_mutex_: keeps the first refusal of a state message.
  void refuse(std::string why);
  // Under state_mutex_: joints_ is a new state.
  void accept_state();

  VelocitySettings s_;
  double period_;
  std::vector<AxisRef> axes_;
  std::vector<int> command_indices_;
  int command_size_ = 0;
  Link* link_ = nullptr;

  mutable std::mutex state_mutex_;
  Vector x_, joints_;  // joints_: scratch of deliver_joints, sized once
  Clock::time_point last_state_{};
  bool have_state_ = false;
  bool reads_rotation_ = false;  // an axis is rx, ry or rz: the pose's orientation is used
  std::string refused_;          // why a state message was refused (the first one); "" while none was

  mutable std::mutex slot_mutex_;
  std::condition_variable slot_cv_;
  Vector slot_;             // the newest command to publish
  long slot_seq_ = 0;       // posted
  long published_seq_ = 0;  // sent by the publisher thread
  bool moving_ = false;     // the last post was non-zero
  bool rest_sent_ = false;  // stop()'s zero went out and nothing was posted since
  Clock::time_point last_command_{};
  double last_post_wall_ = 0.0;  // s since the epoch
  bool quit_ = false;
  std::thread publisher_;
  std::atomic<long> watchdog_trips_{0};
};

template <class NameAt>
void VelocityCore::deliver_joints(std::size_t names, NameAt name_at, const double* positions, std::size_t count,
                                  std::size_t velocities, std::size_t efforts, const Stamp& stamp) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  if (!refused_.empty()) return;  // the run stops on the first refusal
  if (std::string why = joint_arrays_refusal(names, count, velocities, efforts); !why.empty())
    return refuse(std::move(why));
  if (std::string why = stamp_refusal(stamp, wall_now(), s_.stamps); !why.empty()) return refuse(std::move(why));
  for (int i = 0; i < dof(); ++i) {
    const auto& a = axes_[static_cast<std::size_t>(i)];
    std::size_t k = 0;
    while (k < names && !(a.name == name_at(k))) ++k;
    if (k >= names) return;  // another publisher's joints: ignored
    if (!std::isfinite(positions[k])) return refuse("joint " + a.name + " at " + std::to_string(positions[k]));
    joints_(i) = a.sign * positions[k];
  }
  accept_state();
}

}  // namespace softservo::ros_common
