#include "points_core.hpp"

#include <softservo/error.hpp>
#include <softservo/interrupt.hpp>

#include <cmath>
#include <thread>

namespace softservo::ros_common {

const SettingsSpec<PointsSettings>& PointsSettings::spec() {
  using S = PointsSettings;
  static const auto spec = [] {
    SettingsSpec<S> s;
    s.field("topic", &S::topic)
        .def("/softservo/points")
        .doc("geometry_msgs/PolygonStamped topic: point j = (u, v) in px; a non-finite u or v = invalid");
    s.field("count", &S::count)
        .def(std::int64_t{0})
        .range(0, kMaxPoints)
        .doc("points expected (0 = as many as the first message has); a message of another size is refused");
    s.field("timeout", &S::timeout)
        .def(0.5)
        .range_open_closed(0.0, 60.0)
        .unit("s")
        .doc("no message for this long marks every point invalid; also the wait for the first message at init()");
    s.include(&S::stamps, StampRules::spec());
    return s;
  }();
  return spec;
}

PointsMailbox::PointsMailbox(const PointsSettings& s) : s_(s), count_(s.count) {
  if (s_.topic.empty()) throw ConfigError("topic", "a points topic is needed");
}

namespace {

// Why a message of `count` points cannot be the points ("" when it can);
// `expected`: k, or 0 before the first message fixed it.
std::string points_refusal(const float* xyz, std::size_t count, std::size_t stride, int expected) {
  if (expected > 0 && count != static_cast<std::size_t>(expected))
    return std::to_string(count) + " points, " + std::to_string(expected) + " expected";
  if (count > static_cast<std::size_t>(kMaxPoints))
    return std::to_string(count) + " points, more than " + std::to_string(kMaxPoints);
  for (std::size_t j = 0; j < count; ++j)
    for (std::size_t c = 0; c < 2; ++c)
      if (std::isinf(xyz[j * stride + c]))  // NaN marks a lost point; infinity is no position
        return "point " + std::to_string(j) + " has an infinite " + (c == 0 ? "u" : "v");
  return {};
}

}  // namespace

void PointsMailbox::deliver(const float* xyz, std::size_t count, std::size_t stride, const Stamp& stamp,
                            double receive_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!refused_.empty()) return;  // the run stops on the first refusal
  std::string why = stamp_refusal(stamp, receive_s, s_.stamps);
  if (why.empty()) why = points_refusal(xyz, count, stride, count_);
  if (!why.empty()) {
    refused_ = why + " on " + s_.topic;
    return;
  }
  if (latest_.size() < 2 * count) latest_.resize(2 * count);
  for (std::size_t j = 0; j < count; ++j) {
    latest_[2 * j] = xyz[j * stride];
    latest_[2 * j + 1] = xyz[j * stride + 1];
  }
  latest_points_ = count;
  ++latest_seq_;
  last_msg_ = std::chrono::steady_clock::now();
}

void PointsMailbox::init(const char* who, PointSet& s) {
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!refused_.empty()) throw Error(std::string(who) + ": refused the first message: " + refused_);
      if (latest_seq_ > 0) {
        const int k = static_cast<int>(latest_points_);
        if (count_ == 0) count_ = k;  // later messages of another size are refused
        if (count_ == 0) throw Error(std::string(who) + ": the first message on " + s_.topic + " has no points");
        break;
      }
    }
    if (stop_requested()) throw Interrupted(std::string(who) + ": interrupted while waiting for the first points");
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > s_.timeout)
      throw Error(std::string(who) + ": no message on " + s_.topic + " within timeout (" + std::to_string(s_.timeout) +
                  " s)");
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  s.resize(count_);
  track(s);
}

void PointsMailbox::track(PointSet& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!refused_.empty() && fault_.empty()) fault_ = refused_;  // once: the fault path may allocate
  const bool fresh = refused_.empty() &&
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - last_msg_).count() <= s_.timeout;
  const bool sized = static_cast<int>(latest_points_) == s.size();
  for (int j = 0; j < s.size(); ++j) {
    const auto J = static_cast<std::size_t>(j);
    const bool ok = fresh && sized && std::isfinite(latest_[2 * J]) && std::isfinite(latest_[2 * J + 1]);
    s.valid[J] = ok ? 1 : 0;
    if (ok) {
      s.uv(2 * j) = latest_[2 * J];
      s.uv(2 * j + 1) = latest_[2 * J + 1];
    }
  }
}

}  // namespace softservo::ros_common
