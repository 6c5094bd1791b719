#include "camera_core.hpp"

#include "wall_clock.hpp"

#include <softservo/error.hpp>
#include <softservo/interrupt.hpp>

#include <cmath>
#include <thread>

namespace softservo::ros_common {

const SettingsSpec<CameraSettings>& CameraSettings::spec() {
  using S = CameraSettings;
  static const auto spec = [] {
    SettingsSpec<S> s;
    s.field("topic", &S::topic).def("/camera/image_raw").doc("sensor_msgs/Image topic");
    s.field("encoding", &S::encoding)
        .def("auto")
        .one_of({"auto", "bgr8", "mono8"})
        .doc("frames handed on: auto keeps grey encodings grey and converts every other one to bgr8");
    s.field("stamp", &S::stamp)
        .def("header")
        .one_of({"header", "arrival"})
        .doc(
            "frame time from the image's header stamp, or from its arrival (a bag replayed with its recording's "
            "stamps)");
    s.field("timeout", &S::timeout)
        .def(1.0)
        .range_open_closed(0.0, 60.0)
        .unit("s")
        .doc("no new frame for this long is a fault; also the wait for the first frame at start()");
    s.include(&S::stamps, StampRules::spec());
    return s;
  }();
  return spec;
}

FrameMailbox::FrameMailbox(const CameraSettings& s) : s_(s), use_header_stamp_(s.stamp == "header") {
  if (s_.topic.empty()) throw ConfigError("topic", "an image topic is needed");
}

void FrameMailbox::deliver(const ImageView& image, const Stamp& stamp, double receive_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!refused_.empty()) return;  // the run stops on the first refusal
  std::string why;
  if (use_header_stamp_) why = stamp_refusal(stamp, receive_s, s_.stamps);
  if (why.empty() && decode_image(image, s_.encoding, latest_, why) && latest_seq_ > 0 &&
      (latest_.cols != width_ || latest_.rows != height_))
    why = "image " + std::to_string(latest_.cols) + "x" + std::to_string(latest_.rows) + ", the stream started at " +
          std::to_string(width_) + "x" + std::to_string(height_);
  if (!why.empty()) {
    refused_ = why + " on " + s_.topic;
    return;
  }
  if (latest_seq_ == 0) width_ = latest_.cols, height_ = latest_.rows;  // the size of the stream
  latest_stamp_ = use_header_stamp_ && !stamp.none() ? stamp.seconds() : receive_s;
  ++latest_seq_;
}

void FrameMailbox::wait_first(const char* who) {
  const auto t0 = Clock::now();
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!refused_.empty()) throw Error(std::string(who) + ": refused the first message: " + refused_);
      if (latest_seq_ > 0) {
        last_new_ = Clock::now();
        return;
      }
      if (std::chrono::duration<double>(Clock::now() - t0).count() > s_.timeout)
        throw Error(std::string(who) + ": no image on " + s_.topic + " within timeout (" + std::to_string(s_.timeout) +
                    " s)");
    }
    if (stop_requested()) throw Interrupted(std::string(who) + ": interrupted while waiting for the first frame");
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

bool FrameMailbox::grab(double t, Frame& out) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!refused_.empty()) {
    if (fault_.empty()) fault_ = refused_;  // once: the fault path may allocate
    return false;
  }
  if (latest_seq_ != delivered_seq_) {
    latest_.copyTo(out.image);
    delivered_seq_ = latest_seq_;
    const double age = std::max(0.0, wall_now() - latest_stamp_);
    out.t = std::max(t - age, std::nextafter(last_t_, 1e300));
    last_t_ = out.t;
    out.index = next_index_++;
    log_stamp_ = latest_stamp_;
    log_age_ = age;
    last_new_ = Clock::now();
    return true;
  }
  if (std::chrono::duration<double>(Clock::now() - last_new_).count() > s_.timeout)
    return false;  // stalled: the host stops on a fault
  return !out.image.empty();
}

void FrameMailbox::log_values(VectorRef out) const {
  std::lock_guard<std::mutex> lock(mutex_);
  out(0) = log_stamp_ > 0 ? log_stamp_ - log_epoch() : 0.0;
  out(1) = log_age_;
}

}  // namespace softservo::ros_common
