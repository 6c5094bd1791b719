// `ros.points`: a tracker whose points come from a topic, so a lab's own
// perception (a marker detector, a segmentation node) can feed softservo.
//
// Message: geometry_msgs/PolygonStamped. points[j] = (u, v) of tracked
// point j in pixels of the image the features are defined in (x = u to the
// right, y = v down; z is ignored). A point with a non-finite u or v is
// invalid (occluded, lost), so a publisher can mark points it lost without
// renumbering the rest.
//
// Rules:
//   * k is `count`, or (count = 0) the size of the first message;
//   * a message of another size marks every point invalid (never guessed);
//   * no message for `timeout` marks every point invalid: the host's
//     invalid-point handling (hold, then stop) takes over;
//   * the frame, if any, is ignored: the points are someone else's work.
#pragma once

#include <softservo/deferred_pixels.hpp>
#include <softservo/tracker.hpp>

#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace softservo::ros_plugins {

class RosPoints final : public Tracker, public PixelFree {
 public:
  static std::vector<ParamSpec> params();
  explicit RosPoints(const Context& ctx);
  ~RosPoints() override;

  void init(const Frame* first, const TrackContext& ctx, PointSet& s) override;
  void track(const Frame* frame, const TrackContext& ctx, PointSet& s) override;
  int point_count() const override { return count_ > 0 ? count_ : -1; }

  // Called by the subscription (spinner thread): u, v pairs.
  void deliver(const std::vector<double>& uv);

 private:
  struct Link;
  std::unique_ptr<Link> link_;
  std::string topic_;
  int count_;
  double timeout_, master_timeout_;

  std::mutex mutex_;
  std::vector<double> latest_;  // 2 × points of the newest message
  long latest_seq_ = 0;
  std::chrono::steady_clock::time_point last_msg_{};
};

}  // namespace softservo::ros_plugins
