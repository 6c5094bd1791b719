// `ros2.points`: a tracker whose points come from a ROS 2
// geometry_msgs/msg/PolygonStamped topic (a lab's own perception node). The
// rules (k, invalid points, the timeout) are ros_common's PointsMailbox
// (points_core.hpp), the same as `ros.points`'s; the frame, if any, is
// ignored.
#pragma once

#include "points_core.hpp"

#include <softservo/deferred_pixels.hpp>
#include <softservo/input_fault.hpp>
#include <softservo/tracker.hpp>

#include <memory>
#include <string>

namespace softservo::ros2_plugins {

class Subscription;

class Ros2Points final : public Tracker, public PixelFree, public InputFault {
 public:
  static std::vector<ParamSpec> params();
  explicit Ros2Points(const Context& ctx);
  ~Ros2Points() override;

  void init(const Frame* first, const TrackContext& ctx, PointSet& s) override;
  void track(const Frame*, const TrackContext&, PointSet& s) override { points_.track(s); }
  int point_count() const override { return points_.point_count(); }
  const char* input_fault() const noexcept override { return points_.input_fault(); }

 private:
  std::string topic_, qos_;
  ros_common::PointsMailbox points_;
  std::unique_ptr<Subscription> sub_;
};

}  // namespace softservo::ros2_plugins
