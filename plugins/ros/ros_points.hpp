// `ros.points`: a tracker whose points come from a geometry_msgs/
// PolygonStamped topic, so a lab's own perception (a marker detector, a
// segmentation node) can feed softservo. The rules (k, invalid points, the
// timeout) are ros_common's PointsMailbox (points_core.hpp), the same as
// `ros2.points`'s; the frame, if any, is ignored.
#pragma once

#include "points_core.hpp"

#include <softservo/deferred_pixels.hpp>
#include <softservo/input_fault.hpp>
#include <softservo/tracker.hpp>

#include <memory>
#include <string>

namespace softservo::ros_plugins {

class RosPoints final : public Tracker, public PixelFree, public InputFault {
 public:
  static std::vector<ParamSpec> params();
  explicit RosPoints(const Context& ctx);
  ~RosPoints() override;

  void init(const Frame* first, const TrackContext& ctx, PointSet& s) override;
  void track(const Frame*, const TrackContext&, PointSet& s) override { points_.track(s); }
  int point_count() const override { return points_.point_count(); }
  const char* input_fault() const noexcept override { return points_.input_fault(); }

 private:
  struct Link;
  std::unique_ptr<Link> link_;
  std::string topic_;
  double master_timeout_;
  ros_common::PointsMailbox points_;
};

}  // namespace softservo::ros_plugins
