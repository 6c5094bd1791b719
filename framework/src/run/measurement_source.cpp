#include "run/measurement_source.hpp"

#include "softservo/deferred_pixels.hpp"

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
  // A camera that can finish its pixels after grab() is let do so
  // (softservo/deferred_pixels.hpp): they are waited for only where they
  // are read, by the tracker (unless it is PixelFree) or by an observer.
  InThreadSource(Pipeline& p, Frame& frame, PointSet& tracked)
      : p_(p),
        frame_(frame),
        tracked_(tracked),
        deferred_(dynamic_cast<DeferredPixels*>(p.camera.get())),
        tracker_reads_pixels_(dynamic_cast<const PixelFree*>(p.tracker.get()) == nullptr),
        input_(p) {
    if (deferred_) deferred_->defer_pixels(true);
  }
  ~InThreadSource() override {
    if (!deferred_) return;
    deferred_->finish_pixels();
    deferred_->defer_pixels(false);
  }

  Measured measure(double t, VectorCRef x, bool drop, MeasurementView out) override {
    if (drop) return Measured::None;  // the camera is not even asked
    const bool grabbed = !p_.camera || p_.camera->grab(t, frame_);
    if (input_.camera_refused(refusal_)) return Measured::Refused;
    if (!grabbed) return Measured::Failed;
    if (deferred_ && tracker_reads_pixels_) deferred_->finish_pixels();
    p_.tracker->track(p_.camera ? &frame_ : nullptr, TrackContext{t, x}, tracked_);
    if (input_.tracker_refused(refusal_)) return Measured::Refused;
    copy_points(tracked_, out.s);
    out.x = x;
    out.t = t;
    return Measured::New;
  }
  const Frame* frame() const override {
    if (deferred_) deferred_->finish_pixels();
    return p_.camera ? &frame_ : nullptr;
  }

 private:
  Pipeline& p_;
  Frame& frame_;
  PointSet& tracked_;
  DeferredPixels* deferred_;  // the camera, when it can defer its pixels
  bool tracker_reads_pixels_;
  InputWatch input_;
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
    if (m->refused) {
      refusal_ = m->refusal;
      return Measured::Refused;
    }
    if (!m->camera_ok) return Measured::Failed;
    if (drop) return Measured::None;  // taken, and thrown away
    copy_points(m->s, out.s);
    out.x = m->x;
    out.t = m->t;
    return Measured::New;
  }
  const Frame* frame() const override { return nullptr; }
  bool own_thread() const override { return true; }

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
