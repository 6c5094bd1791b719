#include "ros_telemetry.hpp"

#include "ros_node.hpp"

#include <softservo/error.hpp>
#include <softservo/settings.hpp>

#include <cv_bridge/cv_bridge.h>
#include <geometry_msgs/PolygonStamped.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <std_msgs/Float64.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>

namespace softservo::ros_plugins {

namespace {

struct TelemetrySettings {
  std::string ns;
  double rate, master_timeout, linger;
  bool overlay;
  static const SettingsSpec<TelemetrySettings>& spec() {
    using S = TelemetrySettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.field("ns", &S::ns).def("/softservo/telemetry").doc("namespace of the topics (NS/eta, NS/state, ...)");
      s.field("rate", &S::rate)
          .def(50.0)
          .range_open_closed(0.0, 10000.0)
          .unit("Hz")
          .doc("most samples per second of loop time (a state change is always sent); ≥ 1/period sends every cycle");
      s.field("overlay", &S::overlay)
          .def(false)
          .doc(
              "also publish the host's overlay (points, targets, error over the frame) as sensor_msgs/Image on "
              "NS/overlay, at the camera's frame rate; keeps the camera in the control thread");
      s.field("master_timeout", &S::master_timeout)
          .def(5.0)
          .range(0.0, 120.0)
          .unit("s")
          .doc("wait at the run's start for the ROS master (ROS_MASTER_URI); none: this observer is disabled");
      s.field("linger", &S::linger)
          .def(0.2)
          .range(0.0, 5.0)
          .unit("s")
          .doc("at the run's end, time given to connected subscribers to receive the final state");
      return s;
    }();
    return spec;
  }
};

// A vector as a Float64MultiArray with one dimension.
void fill(std_msgs::Float64MultiArray& m, const Vector& v, const char* label) {
  m.layout.dim.resize(1);
  m.layout.dim[0].label = label;
  m.layout.dim[0].size = static_cast<unsigned>(v.size());
  m.layout.dim[0].stride = static_cast<unsigned>(v.size());
  m.data.assign(v.data(), v.data() + v.size());
}

// A matrix row-major, with dims rows and cols (the convention of
// std_msgs/MultiArrayLayout: stride of dim 0 = rows × cols).
void fill(std_msgs::Float64MultiArray& m, const Matrix& a) {
  const auto rows = static_cast<unsigned>(a.rows()), cols = static_cast<unsigned>(a.cols());
  m.layout.dim.resize(2);
  m.layout.dim[0].label = "rows", m.layout.dim[0].size = rows, m.layout.dim[0].stride = rows * cols;
  m.layout.dim[1].label = "cols", m.layout.dim[1].size = cols, m.layout.dim[1].stride = cols;
  m.data.resize(static_cast<std::size_t>(rows) * cols);
  for (unsigned i = 0; i < rows; ++i)
    for (unsigned j = 0; j < cols; ++j) m.data[i * cols + j] = a(i, j);
}

}  // namespace

struct RosTelemetry::Link {
  std::unique_ptr<ros::NodeHandle> nh;
  std::unique_ptr<image_transport::ImageTransport> it;
  ros::Publisher eta, error, target, u, x, p, A, H, t, points, state;
  image_transport::Publisher overlay;
};

std::vector<ParamSpec> RosTelemetry::params() { return TelemetrySettings::spec().params(); }

RosTelemetry::RosTelemetry(const Context& ctx) {
  const auto c = ctx.params.as<TelemetrySettings>();
  ns_ = c.ns;
  rate_ = c.rate;
  master_timeout_ = c.master_timeout;
  linger_ = c.linger;
  overlay_ = c.overlay;
  if (ns_.empty()) throw ConfigError("ns", "a namespace is needed, e.g. /softservo/telemetry");
  while (ns_.size() > 1 && ns_.back() == '/') ns_.pop_back();
}

RosTelemetry::~RosTelemetry() { stop_thread(); }  // then the publishers go with link_

void RosTelemetry::stop_thread() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void RosTelemetry::on_start(const ObserverView& view) {
  ensure_node(master_timeout_, "ros.telemetry");
  link_ = std::make_unique<Link>();
  link_->nh = std::make_unique<ros::NodeHandle>();
  auto& nh = *link_->nh;
  auto array = [&](const char* name) { return nh.advertise<std_msgs::Float64MultiArray>(ns_ + "/" + name, 10); };
  link_->eta = array("eta"), link_->error = array("err"), link_->target = array("target");
  link_->u = array("u"), link_->x = array("x"), link_->p = array("p"), link_->A = array("A");
  link_->H = nh.advertise<std_msgs::Float64>(ns_ + "/H", 10);
  link_->t = nh.advertise<std_msgs::Float64>(ns_ + "/t", 10);
  link_->points = nh.advertise<geometry_msgs::PolygonStamped>(ns_ + "/points", 10);
  link_->state = nh.advertise<std_msgs::String>(ns_ + "/state", 1, /*latch=*/true);
  if (overlay_) {
    link_->it = std::make_unique<image_transport::ImageTransport>(nh);
    link_->overlay = link_->it->advertise(ns_ + "/overlay", 2);
  }
  // Every buffer at its run size now, so on_cycle only copies.
  for (Sample* s : {&mailbox_, &sending_}) {
    s->eta = view.eta, s->error = view.error, s->target = view.target, s->u = view.u, s->x = view.x, s->p = view.p;
    s->jacobian = view.jacobian;
    s->points = view.points;
    s->state.reserve(256);
  }
  started_ = true;
  thread_ = std::thread([this] { publish_loop(); });
  copy_into_mailbox(view, to_string(view.state));
}

void RosTelemetry::copy_into_mailbox(const ObserverView& v, const char* state) {
  // Eigen and std::vector assignments into buffers of the same size and a
  // string within its capacity: no allocation.
  mailbox_.t = v.t, mailbox_.cycle = v.cycle, mailbox_.energy = v.energy;
  mailbox_.state.assign(state, std::min<std::size_t>(std::strlen(state), mailbox_.state.capacity()));
  mailbox_.eta = v.eta, mailbox_.error = v.error, mailbox_.target = v.target;
  mailbox_.u = v.u, mailbox_.x = v.x, mailbox_.p = v.p, mailbox_.jacobian = v.jacobian;
  mailbox_.points.uv = v.points.uv;
  mailbox_.points.valid = v.points.valid;
  if (v.overlay) {
    v.overlay->copyTo(mailbox_.overlay);  // reuses the buffer once the size is stable
    mailbox_.has_overlay = true;
  }
  fresh_ = true;
}

void RosTelemetry::on_cycle(const ObserverView& view) {
  if (!started_) return;
  const char* state = to_string(view.state);
  const bool changed = std::strcmp(state, last_state_) != 0;
  if (!changed && !view.overlay && view.t + 1e-9 < next_t_) return;
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) {  // the publisher is copying the last sample out: skip, never wait
    ++dropped_;
    return;
  }
  copy_into_mailbox(view, state);
  lock.unlock();
  wake_.notify_one();
  last_state_ = state;
  if (view.t + 1e-9 >= next_t_) next_t_ = view.t + 1.0 / rate_;
}

void RosTelemetry::on_finish(const ObserverView& view) {
  if (!started_) return;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    copy_into_mailbox(view, "");
    mailbox_.state = view.stop_reason[0] ? view.stop_reason : to_string(view.state);  // whole, however long
    final_ = true;
    wake_.notify_one();
    done_.wait_for(lock, std::chrono::seconds(2), [&] { return final_published_; });
  }
  // roscpp sends on its own threads: give connected subscribers the final state.
  if (link_->state.getNumSubscribers() > 0) std::this_thread::sleep_for(std::chrono::duration<double>(linger_));
  stop_thread();
  if (dropped_ > 0) ROS_DEBUG("ros.telemetry: %ld samples dropped (publisher busy)", dropped_);
}

void RosTelemetry::publish_loop() {
  std::string last_state;
  for (;;) {
    bool is_final = false;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return quit_ || fresh_; });
      if (!fresh_ && quit_) return;
      // Swap, not copy: the mailbox gets the previous buffers, of the same sizes.
      std::swap(mailbox_, sending_);
      mailbox_.has_overlay = false;
      fresh_ = false;
      is_final = final_;
    }
    const bool changed = sending_.state != last_state;
    if (changed) last_state = sending_.state;
    publish(sending_, changed);
    if (is_final) {
      std::lock_guard<std::mutex> lock(mutex_);
      final_published_ = true;
      done_.notify_all();
    }
  }
}

void RosTelemetry::publish(const Sample& s, bool state_changed) {
  auto& l = *link_;
  std_msgs::Float64MultiArray m;
  fill(m, s.eta, "eta"), l.eta.publish(m);
  fill(m, s.error, "err"), l.error.publish(m);
  fill(m, s.target, "target"), l.target.publish(m);
  fill(m, s.u, "u"), l.u.publish(m);
  fill(m, s.x, "x"), l.x.publish(m);
  fill(m, s.p, "p"), l.p.publish(m);
  fill(m, s.jacobian), l.A.publish(m);
  std_msgs::Float64 f;
  f.data = s.energy, l.H.publish(f);
  f.data = s.t, l.t.publish(f);
  geometry_msgs::PolygonStamped poly;
  poly.header.stamp = ros::Time::now();
  poly.header.seq = static_cast<std::uint32_t>(std::max(0L, s.cycle));
  for (int i = 0; i < s.points.size(); ++i) {
    geometry_msgs::Point32 q;
    const bool ok = s.points.valid[static_cast<std::size_t>(i)] != 0;
    q.x = ok ? static_cast<float>(s.points.uv(2 * i)) : std::numeric_limits<float>::quiet_NaN();
    q.y = ok ? static_cast<float>(s.points.uv(2 * i + 1)) : std::numeric_limits<float>::quiet_NaN();
    poly.polygon.points.push_back(q);
  }
  l.points.publish(poly);
  if (state_changed) {
    std_msgs::String st;
    st.data = s.state;
    l.state.publish(st);
  }
  if (s.has_overlay && overlay_) {
    std_msgs::Header h;
    h.stamp = poly.header.stamp;
    h.frame_id = "softservo_overlay";
    l.overlay.publish(cv_bridge::CvImage(h, "bgr8", s.overlay).toImageMsg());
  }
}

}  // namespace softservo::ros_plugins
