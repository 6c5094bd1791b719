// Where a cycle's measurement comes from: the camera and the tracker, called
// in the control thread, or on their own acquisition thread (wall clock).
// The measure stage sees one interface for both.
#pragma once

#include "run/acquisition.hpp"
#include "run/input_refusal.hpp"
#include "run/pipeline.hpp"

#include <memory>

namespace softservo::host {

// The points of one measurement, with the x and loop time they belong to.
struct MeasurementView {
  PointSet& s;
  Vector& x;
  double& t;
};

enum class Measured {
  New,      // `out` holds a new measurement
  None,     // nothing new this cycle (a slow tracker, or a dropped frame)
  Failed,   // the camera stream ended or failed
  Refused,  // the camera or the tracker refused its input (refusal() says why)
};

class MeasurementSource {
 public:
  virtual ~MeasurementSource();
  // Called once, after the first measurement and before the first cycle.
  virtual void start() {}
  virtual void stop() {}
  // [loop] A measurement asked for at loop time t, with the robots at x.
  // `drop`: a fault drops this cycle's frame (nothing new may be returned).
  virtual Measured measure(double t, VectorCRef x, bool drop, MeasurementView out) = 0;
  // The frame the observers may read this cycle, its pixels finished
  // (nullptr: none in this thread). Ask only when someone reads it.
  virtual const Frame* frame() const = 0;
  // After a Refused measure(): "camera input refused: ..." or "tracker
  // input refused: ..." (softservo/input_fault.hpp).
  const char* refusal() const { return refusal_.c_str(); }
  // True when camera and tracker run on a thread of their own (for summary.json).
  virtual bool own_thread() const { return false; }

 protected:
  RefusalText refusal_;
};

// Camera and tracker in the control thread. `frame` holds the first frame,
// grabbed during set-up; `tracked` is the tracker's own point set.
std::unique_ptr<MeasurementSource> make_in_thread_source(Pipeline& p, Frame& frame, PointSet& tracked);

// Camera and tracker on the acquisition thread (run/acquisition.hpp): the
// loop takes the newest finished measurement and never waits. The frame
// then belongs to that thread.
std::unique_ptr<MeasurementSource> make_threaded_source(Pipeline& p, Frame& frame, const PointSet& tracked,
                                                        VectorCRef x0);

}  // namespace softservo::host
