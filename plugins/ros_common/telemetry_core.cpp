#include "telemetry_core.hpp"

#include <softservo/error.hpp>

#include <algorithm>
#include <chrono>
#include <cstring>

namespace softservo::ros_common {

const SettingsSpec<TelemetrySettings>& TelemetrySettings::spec() {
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
    s.field("linger", &S::linger)
        .def(0.2)
        .range(0.0, 5.0)
        .unit("s")
        .doc("at the run's end, time given to connected subscribers to receive the final state");
    s.include(&S::markers, MarkerSettings::spec());
    return s;
  }();
  return spec;
}

TelemetryCore::TelemetryCore(const TelemetrySettings& s) : s_(s) {
  if (s_.ns.empty()) throw ConfigError("ns", "a namespace is needed, e.g. /softservo/telemetry");
  while (s_.ns.size() > 1 && s_.ns.back() == '/') s_.ns.pop_back();
  if (s_.markers.principal_point.size() != 2) throw ConfigError("principal_point", "needs two numbers, [cx, cy] in px");
}

TelemetryCore::~TelemetryCore() { stop_thread(); }

void TelemetryCore::stop_thread() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void TelemetryCore::on_start(const ObserverView& view) {
  connect();
  // Every buffer at its run size now, so on_cycle only copies.
  for (TelemetrySample* s : {&mailbox_, &sending_}) {
    s->eta = view.eta, s->error = view.error, s->target = view.target, s->u = view.u, s->x = view.x, s->p = view.p;
    s->jacobian = view.jacobian;
    s->points = view.points;
    s->state.reserve(256);
  }
  started_ = true;
  thread_ = std::thread([this] { publish_loop(); });
  std::lock_guard<std::mutex> lock(mutex_);
  copy_into_mailbox(view, to_string(view.state));
  wake_.notify_one();
}

void TelemetryCore::copy_into_mailbox(const ObserverView& v, const char* state) {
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

void TelemetryCore::on_cycle(const ObserverView& view) {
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
  if (view.t + 1e-9 >= next_t_) next_t_ = view.t + 1.0 / s_.rate;
}

void TelemetryCore::on_finish(const ObserverView& view) {
  if (!started_) return;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    copy_into_mailbox(view, "");
    mailbox_.state = view.stop_reason[0] ? view.stop_reason : to_string(view.state);  // whole, however long
    final_ = true;
    wake_.notify_one();
    done_.wait_for(lock, std::chrono::seconds(2), [&] { return final_published_; });
  }
  // The middleware sends on its own threads: give connected subscribers the final state.
  if (state_subscribed()) std::this_thread::sleep_for(std::chrono::duration<double>(s_.linger));
  stop_thread();
}

void TelemetryCore::publish_loop() {
  std::string last_state;
  std::vector<Marker> markers;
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
    if (s_.markers.enabled) build_markers(s_.markers, sending_, markers);
    publish(sending_, changed, markers);
    if (is_final) {
      std::lock_guard<std::mutex> lock(mutex_);
      final_published_ = true;
      done_.notify_all();
    }
  }
}

}  // namespace softservo::ros_common
