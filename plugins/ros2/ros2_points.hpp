// `ros2.points`: a tracker whose points come from a ROS 2
// geometry_msgs/msg/PolygonStamped topic (a lab's own perception node). The
// rules (k, invalid points, the timeout) are ros_common's PointsMailbox
// (points_core.hpp), the same as `ros.points`'s; the frame, if any, is
// ignored.
#pragma once

#include "mailbox_points.hpp"

#include <memory>
#include <string>

namespace softservo::ros2 {

class Subscription;

class Ros2Points final : public ros_common::MailboxPoints {
 public:
  static std::vector<ParamSpec> params();
  explicit Ros2Points(const Context& ctx);
  ~Ros2Points() override;

  void init(const Frame* first, const TrackContext& ctx, PointSet& s) override;

 private:
  std::string qos_;
  std::unique_ptr<Subscription> sub_;  // destroyed before the mailbox: no callback after
};

}  // namespace softservo::ros2
