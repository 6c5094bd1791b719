// What `ros.points` and `ros2.points` are alike: a Tracker without pixels
// whose points come through a PointsMailbox (points_core.hpp), with its
// keys, rules and input fault. A family's class adds the transport: its
// init() subscribes to topic() and hands each message to points(), then
// calls points().init.
#pragma once

#include "points_core.hpp"

#include <softservo/deferred_pixels.hpp>
#include <softservo/input_fault.hpp>
#include <softservo/tracker.hpp>

#include <string>

namespace softservo::ros_common {

class MailboxPoints : public Tracker, public PixelFree, public InputFault {
 public:
  void track(const Frame*, const TrackContext&, PointSet& s) override { points_.track(s); }
  int point_count() const override { return points_.point_count(); }
  const char* input_fault() const noexcept override { return points_.input_fault(); }

 protected:
  explicit MailboxPoints(const PointsSettings& common) : topic_(common.topic), points_(common) {}
  const std::string& topic() const { return topic_; }
  PointsMailbox& points() { return points_; }

 private:
  std::string topic_;
  PointsMailbox points_;
};

}  // namespace softservo::ros_common
