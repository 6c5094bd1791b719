#include "run/acquisition.hpp"

#include <algorithm>

namespace softservo::host {

namespace {
Measurement sized(const PointSet& s0, VectorCRef x0) {
  Measurement m;
  m.s = s0;
  m.x = x0;
  return m;
}
}  // namespace

Acquisition::Acquisition(Pipeline& p, const PointSet& s0, VectorCRef x0, Frame& frame)
    : p_(p), frame_(frame), input_(p), work_(s0), requests_(Request{0.0, x0}), results_(sized(s0, x0)) {}

Acquisition::~Acquisition() { stop(); }

void Acquisition::start() {
  if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
}

void Acquisition::stop() {
  if (!thread_.joinable()) return;
  quit_.store(true);
  kicks_.fetch_add(1);
  kicks_.notify_one();
  thread_.join();
}

void Acquisition::request(double t, VectorCRef x) {
  Request& r = requests_.write_slot();
  r.t = t;
  r.x = x;  // same size: no allocation
  requests_.publish();
  kicks_.fetch_add(1, std::memory_order_release);
  kicks_.notify_one();
}

const Measurement* Acquisition::take() { return results_.update() ? &results_.read() : nullptr; }

void Acquisition::run() {
  std::uint32_t seen = 0;
  long seq = 0;
  for (;;) {
    kicks_.wait(seen, std::memory_order_acquire);
    seen = kicks_.load(std::memory_order_acquire);
    if (quit_.load()) return;
    if (!requests_.update()) continue;
    const Request& r = requests_.read();
    Measurement& m = results_.write_slot();
    m.camera_ok = !p_.camera || p_.camera->grab(r.t, frame_);
    m.refused = input_.camera_refused(m.refusal);
    // The tracker updates its own persistent point set (it may start from
    // the previous points); the slot gets a copy of the same size.
    if (m.camera_ok && !m.refused) {
      p_.tracker->track(p_.camera ? &frame_ : nullptr, TrackContext{r.t, r.x}, work_);
      m.refused = input_.tracker_refused(m.refusal);
    }
    m.s.uv = work_.uv;
    std::copy(work_.valid.begin(), work_.valid.end(), m.s.valid.begin());
    m.x = r.x;
    m.t = r.t;
    m.seq = ++seq;
    results_.publish();
    done_.fetch_add(1, std::memory_order_relaxed);
  }
}

}  // namespace softservo::host
