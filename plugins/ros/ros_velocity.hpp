// `ros.velocity`: a velocity-controlled robot over ROS 1, for the two
// common targets:
//   * command_type = "twist": geometry_msgs/TwistStamped, a Cartesian
//     velocity interface (a servo node, a mobile base, a sim);
//   * command_type = "float64_array": std_msgs/Float64MultiArray, the
//     command topic of a ros_control JointGroupVelocityController;
// and the state x from geometry_msgs/PoseStamped (state_type = "pose") or
// sensor_msgs/JointState ("joint_state"). `axes` maps each task coordinate
// onto the messages (axis_mapping.hpp).
//
// Safety behaviour:
//   * start() waits for the master and the first state (start_timeout),
//     polling the host's stop request (Ctrl-C obeyed before the first cycle);
//   * a state older than stale_timeout makes command() a fault — zero
//     velocity published, never the command: the host stops the run;
//   * non-finite or over-limit commands are refused: zero published, fault;
//   * stop() — every end of a run: converged, timeout, fault, SIGINT, SIGTERM
//     (the host's handler stops the loop, which calls stop()) — publishes
//     zero velocity and waits until it has left the process;
//   * a watchdog publishes zero when command() has not been called for
//     watchdog_periods periods while moving (a hung host): a ROS velocity
//     controller keeps its last command otherwise.
//
// command() only hands u to a publisher thread (a fixed-size slot), so the
// control thread neither allocates nor waits on roscpp's serialisation.
#pragma once

#include "axis_mapping.hpp"

#include <softservo/robot.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>

namespace softservo::ros_plugins {

class RosVelocityRobot final : public Robot {
 public:
  static std::vector<ParamSpec> params();
  explicit RosVelocityRobot(const Context& ctx);
  ~RosVelocityRobot() override;

  int dof() const override { return static_cast<int>(axes_.size()); }
  void start() override;
  void read(VectorRef x) override;
  Status command(VectorCRef u, double dt) override;
  Status stop() override;
  double max_velocity() const override { return max_velocity_; }

  // state_age: s since the newest state; command_time: the wall clock (s
  // after log_epoch(), ros_node.hpp, as ros.camera's `stamp` column) at
  // which this cycle's command was handed to the publisher: the two give
  // the image stamp to command latency (bench/ros).
  std::vector<std::string> log_columns() const override { return {"state_age", "command_time"}; }
  void log_values(VectorRef out) const override;

  // Called by the state subscription (spinner thread) with raw values:
  // Cartesian (x y z roll pitch yaw) or one per joint name; `names` null
  // for Cartesian.
  void deliver_cartesian(const double raw[6]);
  void deliver_joints(const std::vector<std::string>& names, const std::vector<double>& positions);

 private:
  using Clock = std::chrono::steady_clock;
  struct Link;  // publisher and subscription (ros_velocity.cpp)
  // Hands v to the publisher thread; returns the slot's sequence number.
  long post(VectorCRef v);
  void publisher_loop();
  // Publishes zero now and waits (bounded) until it was sent.
  bool publish_zero_and_wait();

  std::unique_ptr<Link> link_;
  std::vector<AxisRef> axes_;
  std::vector<int> command_indices_;
  std::string command_topic_, command_type_, state_topic_, state_type_, frame_id_;
  int command_size_;
  double stale_timeout_, start_timeout_, master_timeout_, max_velocity_, period_;
  int watchdog_periods_;

  mutable std::mutex state_mutex_;
  Vector x_;
  Clock::time_point last_state_{};
  bool have_state_ = false;

  mutable std::mutex slot_mutex_;
  std::condition_variable slot_cv_;
  Vector slot_;             // the newest command to publish
  long slot_seq_ = 0;       // posted
  long published_seq_ = 0;  // sent by the publisher thread
  bool moving_ = false;     // the last post was non-zero
  Clock::time_point last_command_{};
  double last_post_wall_ = 0.0;  // s since the epoch
  bool quit_ = false;
  std::thread publisher_;
  std::atomic<long> watchdog_trips_{0};
};

}  // namespace softservo::ros_plugins
