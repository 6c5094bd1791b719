// What `ros.points` and `ros2.points` share: their keys and the rules that
// turn geometry_msgs/PolygonStamped messages into tracked points.
//
// points[j] = (u, v) of tracked point j in pixels of the image the features
// are defined in (x = u to the right, y = v down; z is ignored). A point
// with a non-finite u or v is invalid (occluded, lost), so a publisher can
// mark points it lost without renumbering the rest.
//   * k is `count`, or (count = 0) the size of the first message (at most
//     kMaxPoints);
//   * no message for `timeout` marks every point invalid: the host's
//     invalid-point handling (hold, then stop) takes over;
//   * a message of another size, with an infinite u or v, or whose stamp
//     breaks a rule of input_rules.hpp, is refused: before the first
//     message init() fails with the reason; later, every point is marked
//     invalid and input_fault() gives the reason, so the host stops the run
//     on that fault. The first refusal is kept; later messages are ignored.
// No ROS header: each family feeds it from its own subscription.
#pragma once

#include "input_rules.hpp"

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
  StampRules stamps;
  static const SettingsSpec<PointsSettings>& spec();
};

// The most points a message may carry (the largest `count`).
inline constexpr int kMaxPoints = 1000;

class PointsMailbox {
 public:
  explicit PointsMailbox(const PointsSettings& s);

  // The receive thread: a message's points, as (x, y) pairs of floats
  // `stride` floats apart (Point32 is x, y, z: stride 3), with its header
  // stamp and its arrival (wall_now()). Copies into a buffer that only
  // grows; a message that breaks a rule is refused (above).
  void deliver(const float* xyz, std::size_t count, std::size_t stride, const Stamp& stamp, double receive_s);

  // Tracker::init: waits up to `timeout` for the first message (Error naming
  // `who` and the topic, or Interrupted), fixes k, then fills `s`.
  void init(const char* who, PointSet& s);
  // [acquire] Tracker::track.
  void track(PointSet& s);
  int point_count() const { return count_ > 0 ? count_ : -1; }
  // [acquire] softservo::InputFault, on the thread that tracks: the refusal
  // track() last saw, or nullptr.
  const char* input_fault() const { return fault_.empty() ? nullptr : fault_.c_str(); }

 private:
  PointsSettings s_;
  int count_;
  std::mutex mutex_;
  std::vector<double> latest_;  // 2 × points of the newest message
  std::size_t latest_points_ = 0;
  long latest_seq_ = 0;
  std::chrono::steady_clock::time_point last_msg_{};
  std::string refused_;  // why a message was refused (the first one); "" while none was
  std::string fault_;    // the tracking thread's copy of refused_, for input_fault()
};

}  // namespace softservo::ros_common
