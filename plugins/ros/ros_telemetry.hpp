// `ros.telemetry`: an observer (softservo/observer.hpp) that publishes the
// run as ROS 1 topics while it goes on, for rqt_plot, rostopic, rviz and a
// lab's own dashboards: η, Δη, η*, u, x, p, Â, H, t, the tracked points, the
// run state, the points, targets and error as a visualization_msgs/
// MarkerArray and, with `overlay = true`, the host's overlay image
// (docs/ros.md has the names and message types).
//
// The hand-over from the control thread (never a wait, never an allocation)
// is ros_common's TelemetryCore (telemetry_core.hpp), the same as
// `ros2.telemetry`'s; this class advertises the topics and fills the
// messages on the publisher thread.
#pragma once

#include "telemetry_core.hpp"

#include <memory>

namespace softservo::ros {

class RosTelemetry final : public ros_common::TelemetryCore {
 public:
  static std::vector<ParamSpec> params();
  explicit RosTelemetry(const Context& ctx);
  ~RosTelemetry() override;

 private:
  struct Link;  // the publishers (ros_telemetry.cpp)
  void connect() override;
  void publish(const ros_common::TelemetrySample& s, bool state_changed,
               const std::vector<ros_common::Marker>& markers) override;
  bool state_subscribed() override;

  std::unique_ptr<Link> link_;
  double master_timeout_;
};

}  // namespace softservo::ros
