// `ros.points`: a tracker whose points come from a geometry_msgs/
// PolygonStamped topic, so a lab's own perception (a marker detector, a
// segmentation node) can feed softservo. The rules (k, invalid points, the
// timeout) are ros_common's PointsMailbox (points_core.hpp), the same as
// `ros2.points`'s (ros_common's MailboxPoints); the frame, if any, is
// ignored. This class subscribes.
#pragma once

#include "mailbox_points.hpp"

#include <memory>
#include <string>

namespace softservo::ros {

class RosPoints final : public ros_common::MailboxPoints {
 public:
  static std::vector<ParamSpec> params();
  explicit RosPoints(const Context& ctx);
  ~RosPoints() override;

  void init(const Frame* first, const TrackContext& ctx, PointSet& s) override;

 private:
  struct Link;
  std::unique_ptr<Link> link_;
  double master_timeout_;
};

}  // namespace softservo::ros
