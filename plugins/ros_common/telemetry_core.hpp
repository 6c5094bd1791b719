// What `ros.telemetry` and `ros2.telemetry` share: their keys, the sample
// of a cycle, and the hand-over from the control thread to the publisher
// thread, so the observer behaves the same over ROS 1 and ROS 2. A family
// supplies the connection (connect) and the messages (publish).
//
// The control thread never waits on the middleware: on_cycle() copies the
// view into a preallocated one-sample mailbox (newest wins; a cycle that
// finds the mailbox busy is dropped, never waited for) at most `rate` times
// per second of loop time, or when the state changes; the publisher thread
// builds the messages and publishes them. So on_cycle neither allocates nor
// blocks, and a slow network costs samples, not cycles. At the end the stop
// reason is published and connected subscribers get `linger` s to take it.
#pragma once

#include "markers.hpp"

#include <softservo/observer.hpp>
#include <softservo/settings.hpp>

#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace softservo::ros_common {

struct TelemetrySettings {
  std::string ns;
  double rate = 50.0, linger = 0.2;
  bool overlay = false;
  MarkerSettings markers;
  static const SettingsSpec<TelemetrySettings>& spec();
};

// One published sample; sized in on_start, overwritten in place after.
struct TelemetrySample {
  double t = 0.0, energy = 0.0;
  long cycle = -1;
  std::string state;  // capacity reserved in on_start: short names never reallocate
  Vector eta, error, target, u, x, p;
  Matrix jacobian;
  PointSet points;
  cv::Mat overlay;
  bool has_overlay = false;
};

class TelemetryCore : public Observer {
 public:
  explicit TelemetryCore(const TelemetrySettings& s);
  ~TelemetryCore() override;

  bool wants_overlay() const override { return s_.overlay; }
  void on_start(const ObserverView& view) final;
  void on_cycle(const ObserverView& view) final;
  void on_finish(const ObserverView& view) final;

  const TelemetrySettings& settings() const { return s_; }
  // NS/name, NS without a trailing '/'.
  std::string topic(const char* name) const { return s_.ns + "/" + name; }

 protected:
  // on_start, before the first sample: connect and advertise the topics.
  // May throw (which disables the observer, observer.hpp).
  virtual void connect() = 0;
  // The publisher thread: every topic of one sample; the state topic only
  // when it changed. `markers` is the sample as rviz markers.
  virtual void publish(const TelemetrySample& s, bool state_changed, const std::vector<Marker>& markers) = 0;
  // Whether anybody takes the state topic (the final state lingers for them).
  virtual bool state_subscribed() = 0;
  // The derived class's destructor calls it first: no publish() runs after.
  void stop_thread();

 private:
  void publish_loop();
  void copy_into_mailbox(const ObserverView& view, const char* state);

  TelemetrySettings s_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  TelemetrySample mailbox_;  // written by the control thread under mutex_
  bool fresh_ = false, final_ = false, final_published_ = false, quit_ = false;
  TelemetrySample sending_;  // the publisher thread's copy
  std::thread thread_;
  bool started_ = false;
  double next_t_ = -1e300;       // loop time of the next rate-limited sample
  const char* last_state_ = "";  // the state last handed over
  long dropped_ = 0;             // samples the control thread found the mailbox busy for
};

}  // namespace softservo::ros_common
