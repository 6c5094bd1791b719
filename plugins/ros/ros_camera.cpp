#include "ros_camera.hpp"

#include "ros_node.hpp"

#include <softservo/error.hpp>
#include <softservo/interrupt.hpp>
#include <softservo/settings.hpp>

#include <cv_bridge/cv_bridge.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <sensor_msgs/image_encodings.h>

#include <cmath>
#include <thread>

namespace softservo::ros_plugins {

namespace {

struct CameraSettings {
  std::string topic, transport, encoding, stamp;
  double timeout, master_timeout;
  static const SettingsSpec<CameraSettings>& spec() {
    using S = CameraSettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.field("topic", &S::topic)
          .def("/camera/image_raw")
          .doc("sensor_msgs/Image topic (the base topic of image_transport)");
      s.field("transport", &S::transport)
          .def("raw")
          .one_of({"raw", "compressed", "theora"})
          .doc("image_transport transport; other than raw needs its transport plugin installed");
      s.field("encoding", &S::encoding)
          .def("auto")
          .one_of({"auto", "bgr8", "mono8"})
          .doc("frames handed on: auto keeps mono8 grey and converts every other encoding to bgr8");
      s.field("stamp", &S::stamp)
          .def("header")
          .one_of({"header", "arrival"})
          .doc(
              "frame time from the image's header stamp, or from its arrival (a bag replayed without "
              "/use_sim_time keeps its recording's stamps)");
      s.field("timeout", &S::timeout)
          .def(1.0)
          .range_open_closed(0.0, 60.0)
          .unit("s")
          .doc("no new frame for this long is a fault; also the wait for the first frame at start()");
      s.field("master_timeout", &S::master_timeout)
          .def(5.0)
          .range(0.0, 120.0)
          .unit("s")
          .doc("wait at start() for the ROS master (ROS_MASTER_URI)");
      return s;
    }();
    return spec;
  }
};

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

struct RosCamera::Link {
  std::unique_ptr<ros::NodeHandle> nh;
  std::unique_ptr<image_transport::ImageTransport> it;
  image_transport::Subscriber sub;
};

std::vector<ParamSpec> RosCamera::params() { return CameraSettings::spec().params(); }

RosCamera::RosCamera(const Context& ctx) {
  const auto conf = ctx.params.as<CameraSettings>();
  topic_ = conf.topic;
  transport_ = conf.transport;
  encoding_ = conf.encoding;
  use_header_stamp_ = conf.stamp == "header";
  timeout_ = conf.timeout;
  master_timeout_ = conf.master_timeout;
  if (topic_.empty()) throw ConfigError("topic", "an image topic is needed");
}

RosCamera::~RosCamera() {
  if (link_) link_->sub.shutdown();  // no callback runs after this returns
}

void RosCamera::start() {
  ensure_node(master_timeout_, "ros.camera");
  link_ = std::make_unique<Link>();
  link_->nh = std::make_unique<ros::NodeHandle>();
  link_->it = std::make_unique<image_transport::ImageTransport>(*link_->nh);
  const std::string want = encoding_;
  const bool header = use_header_stamp_;
  try {
    link_->sub = link_->it->subscribe(
        topic_, 2,
        [this, want, header](const sensor_msgs::ImageConstPtr& msg) {
          const bool grey = msg->encoding == sensor_msgs::image_encodings::MONO8;
          const std::string enc = want == "auto" ? (grey ? "mono8" : "bgr8") : want;
          cv_bridge::CvImageConstPtr img;
          try {
            img = cv_bridge::toCvShare(msg, enc);
          } catch (const std::exception&) {
            return;  // an encoding cv_bridge cannot convert: no frame, the timeout reports it
          }
          deliver(img->image, header ? msg->header.stamp.toSec() : 0.0, ros::Time::now().toSec());
        },
        ros::VoidPtr(), image_transport::TransportHints(transport_));
  } catch (const std::exception& e) {
    throw Error("ros.camera: cannot subscribe to " + topic_ + " (" + transport_ + "): " + e.what());
  }
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (latest_seq_ > 0) {
        width_ = latest_.cols;
        height_ = latest_.rows;
        last_new_ = std::chrono::steady_clock::now();
        return;
      }
    }
    if (stop_requested()) throw Interrupted("ros.camera: interrupted while waiting for the first frame");
    if (seconds_since(t0) > timeout_)
      throw Error("ros.camera: no image on " + topic_ + " within timeout (" + std::to_string(timeout_) + " s)");
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void RosCamera::deliver(const cv::Mat& image, double stamp_s, double receive_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  image.copyTo(latest_);  // same size every time: reuses the buffer
  latest_stamp_ = stamp_s > 0 ? stamp_s : receive_s;
  ++latest_seq_;
}

bool RosCamera::grab(double t, Frame& out) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (latest_seq_ != delivered_seq_) {
      latest_.copyTo(out.image);
      delivered_seq_ = latest_seq_;
      // ros::Time::now() is the wall clock here (no /use_sim_time).
      const double age = std::max(0.0, ros::Time::now().toSec() - latest_stamp_);
      out.t = std::max(t - age, std::nextafter(last_t_, 1e300));
      last_t_ = out.t;
      out.index = next_index_++;
      log_stamp_ = latest_stamp_;
      log_age_ = age;
      last_new_ = std::chrono::steady_clock::now();
      return true;
    }
  }
  if (seconds_since(last_new_) > timeout_) return false;  // stalled: the host stops on a fault
  return !out.image.empty();
}

void RosCamera::log_values(VectorRef out) const {
  std::lock_guard<std::mutex> lock(mutex_);
  out(0) = log_stamp_ > 0 ? log_stamp_ - log_epoch() : 0.0;
  out(1) = log_age_;
}

}  // namespace softservo::ros_plugins
