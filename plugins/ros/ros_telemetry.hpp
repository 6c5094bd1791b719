// `ros.telemetry`: an observer (softservo/observer.hpp) that publishes the
// run as ROS topics while it goes on, for rqt_plot, rostopic and a lab's own
// dashboards: η, Δη, η*, u, x, p, Â, H, t, the tracked points, the run state
// and, with `overlay = true`, the host's overlay image (docs/ros.md has the
// names and message types).
//
// The control thread never waits on ROS: on_cycle() copies the view into a
// preallocated one-sample mailbox (newest wins; a cycle that finds the
// mailbox busy is dropped, never waited for) at most `rate` times per second
// of loop time, or when the state changes; a publisher thread of this
// observer builds the messages and publishes them. So on_cycle neither
// allocates nor blocks, and a slow network costs samples, not cycles.
#pragma once

#include <softservo/observer.hpp>

#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace softservo::ros_plugins {

class RosTelemetry final : public Observer {
 public:
  static std::vector<ParamSpec> params();
  explicit RosTelemetry(const Context& ctx);
  ~RosTelemetry() override;

  bool wants_overlay() const override { return overlay_; }
  void on_start(const ObserverView& view) override;
  void on_cycle(const ObserverView& view) override;
  void on_finish(const ObserverView& view) override;

  // One published sample; sized in on_start, overwritten in place after.
  struct Sample {
    double t = 0.0, energy = 0.0;
    long cycle = -1;
    std::string state;  // capacity reserved in on_start: short names never reallocate
    Vector eta, error, target, u, x, p;
    Matrix jacobian;
    PointSet points;
    cv::Mat overlay;
    bool has_overlay = false;
  };

 private:
  struct Link;  // the publishers (ros_telemetry.cpp)
  void publish_loop();
  void publish(const Sample& s, bool state_changed);
  void copy_into_mailbox(const ObserverView& view, const char* state);
  void stop_thread();

  std::unique_ptr<Link> link_;
  std::string ns_;
  double rate_, master_timeout_, linger_;
  bool overlay_;

  std::mutex mutex_;
  std::condition_variable wake_, done_;
  Sample mailbox_;  // written by the control thread under mutex_
  bool fresh_ = false, final_ = false, final_published_ = false, quit_ = false;
  Sample sending_;  // the publisher thread's copy
  std::thread thread_;
  bool started_ = false;
  double next_t_ = -1e300;       // loop time of the next rate-limited sample
  const char* last_state_ = "";  // the state last handed over
  long dropped_ = 0;             // samples the control thread found the mailbox busy for
};

}  // namespace softservo::ros_plugins
