// What `ros.points` and `ros2.points` share: their keys and the rules that
// turn geometry_msgs/PolygonStamped messages into tracked points.
//
// points[j] = (u, v) of tracked point j in pixels of the image the features
// are defined in (x = u to the right, y = v down; z is ignored). A point
// with a non-finite u or v is invalid (occluded, lost), so a publisher can
// mark points it lost without renumbering the rest.
//   * k is `count`, or (count = 0) the size of the first message;
//   * a message of another size marks every point invalid (never guessed);
//   * no message for `timeout` marks every point invalid: the host's
//     invalid-point handling (hold, then stop) takes over.
// No ROS header: each family feeds it from its own subscription.
#pragma once

#include <softservo/settings.hpp>
#include <softservo/types.hpp>

#include <chrono>
#include <mutex>
#include <string>
#include <vector>

namespace softservo::ros_common {

struct PointsSettings {
  std::string topic;
  int count = 0;
  double timeout = 0.5;
  static const SettingsSpec<PointsSettings>& spec();
};

class PointsMailbox {
 public:
  explicit PointsMailbox(const PointsSettings& s);

  // The receive thread: a message's points, as (x, y) pairs of floats
  // `stride` floats apart (Point32 is x, y, z: stride 3). Copies into a
  // buffer that only grows.
  void deliver(const float* xyz, std::size_t count, std::size_t stride);

  // Tracker::init: waits up to `timeout` for the first message (Error naming
  // `who` and the topic, or Interrupted), fixes k, then fills `s`.
  void init(const char* who, PointSet& s);
  // [acquire] Tracker::track.
  void track(PointSet& s);
  int point_count() const { return count_ > 0 ? count_ : -1; }

 private:
  PointsSettings s_;
  int count_;
  std::mutex mutex_;
  std::vector<double> latest_;  // 2 × points of the newest message
  std::size_t latest_points_ = 0;
  long latest_seq_ = 0;
  std::chrono::steady_clock::time_point last_msg_{};
};

}  // namespace softservo::ros_common
