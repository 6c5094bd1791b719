// `ros2.telemetry`: an observer (softservo/observer.hpp) that publishes the
// run as ROS 2 topics while it goes on — the names of `ros.telemetry`
// (/softservo/telemetry/<name>), ROS 2's message types (std_msgs/msg/
// Float64MultiArray, Float64, String; geometry_msgs/msg/PolygonStamped;
// visualization_msgs/msg/MarkerArray; sensor_msgs/msg/Image) and QoS
// (default; the state transient local, as a latched topic; the overlay
// sensor data). docs/ros2.md has the list.
//
// The hand-over from the control thread (never a wait, never an allocation)
// is ros_common's TelemetryCore (telemetry_core.hpp), the same as
// `ros.telemetry`'s; this class fills the DDS samples on the publisher
// thread.
#pragma once

#include "telemetry_core.hpp"

#include <memory>

namespace softservo::ros2 {

class Ros2Telemetry final : public ros_common::TelemetryCore {
 public:
  static std::vector<ParamSpec> params();
  explicit Ros2Telemetry(const Context& ctx);
  ~Ros2Telemetry() override;

 private:
  struct Link;  // the publications (ros2_telemetry.cpp)
  void connect() override;
  void publish(const ros_common::TelemetrySample& s, bool state_changed,
               const std::vector<ros_common::Marker>& markers) override;
  bool state_subscribed() override;

  std::unique_ptr<Link> link_;
};

}  // namespace softservo::ros2
