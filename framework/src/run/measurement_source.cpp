#include "run/measurement_source.hpp"

#include <algorithm>

namespace softservo::host {

MeasurementSource::~MeasurementSource() = default;

namespace {

void copy_points(const PointSet& from, PointSet& to) {
  to.uv = from.uv;  // same size: no allocation
  std::copy(from.valid.begin(), from.valid.end(), to.valid.begin());
}

class InThreadSource final : public MeasurementSource {
 public:
  InThreadSource(Pipeline& p, Frame& frame, PointSet& tracked) : p_(p), frame_(frame), tracked_(tracked) {}

  Measured measure(double t, VectorCRef x, bool drop, MeasurementView out) override {
    if (drop) return Measured::None;  // the camera is not even asked
    if (p_.camera && !p_.camera->grab(t, frame_)) return Measured::Failed;
    p_.tracker->track(frame(), TrackContext{t, x}, tracked_);
    copy_points(tracked_, out.s);
    out.x = x;
    out.t = t;
    return Measured::New;
  }
  const Frame* frame() const override { return p_.camera ? &frame_ : nullptr; }

 private:
  Pipeline& p_;
  Frame& frame_;
  PointSet& tracked_;
};

class ThreadedSource final : public MeasurementSource {
 public:
  ThreadedSource(Pipeline& p, Frame& frame, const PointSet& tracked, VectorCRef x0)
      : acquisition_(p, tracked, x0, frame) {}

  void start() override { acquisition_.start(); }
  void stop() override { acquisition_.stop(); }
  Measured measure(double t, VectorCRef x, bool drop, MeasurementView out) override {
    acquisition_.request(t, x);
    const Measurement* m = acquisition_.take();
    if (!m) return Measured::None;
    if (!m->camera_ok) return Measured::Failed;
    if (drop) return Measured::None;  // taken, and thrown away
    copy_points(m->s, out.s);
    out.x = m->x;
    out.t = m->t;
    return Measured::New;
  }
  const Frame* frame() const override { return nullptr; }

 private:
  Acquisition acquisition_;
};

}  // namespace

std::unique_ptr<MeasurementSource> make_in_thread_source(Pipeline& p, Frame& frame, PointSet& tracked) {
  return std::make_unique<InThreadSource>(p, frame, tracked);
}

std::unique_ptr<MeasurementSource> make_threaded_source(Pipeline& p, Frame& frame, const PointSet& tracked,
                                                        VectorCRef x0) {
  return std::make_unique<ThreadedSource>(p, frame, tracked, x0);
}

}  // namespace softservo::host
