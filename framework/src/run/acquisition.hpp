// The camera and the tracker on a thread of their own (wall clock), so that a
// slow frame or a slow tracker delays the measurement, never the control
// period. The control thread hands over (t, x) each cycle and takes the
// newest finished measurement; neither side waits for the other (two
// triple buffers and an atomic wake-up counter; nothing allocates once
// running).
//
// A measurement carries the x the tracker was given (for the linear test
// tracker, the x its points are an image of; for a camera, x when the frame
// was asked for), so the estimator pairs δη with the δx of the same
// instants even though the measurement arrives a cycle late.
#pragma once

#include "realtime/triple_buffer.hpp"
#include "run/input_refusal.hpp"
#include "run/pipeline.hpp"

#include <atomic>
#include <thread>

namespace softservo::host {

struct Measurement {
  PointSet s;
  Vector x;        // the x the tracker was given
  double t = 0.0;  // loop time it was asked for
  long seq = 0;    // 1, 2, ... per finished measurement
  bool camera_ok = true;
  bool refused = false;  // the camera or the tracker refused its input: `refusal` says why
  RefusalText refusal;
};

class Acquisition {
 public:
  // `s0`, `x0`: the initial points and coordinates (sizes fixed from them).
  Acquisition(Pipeline& p, const PointSet& s0, VectorCRef x0, Frame& frame);
  ~Acquisition();

  void start();
  void stop();  // joins; safe to call twice

  // [loop] Asks for a measurement at (t, x); never blocks.
  void request(double t, VectorCRef x);
  // [loop] The newest finished measurement (nullptr: none since the last
  // call). Never blocks.
  const Measurement* take();

  long completed() const { return done_.load(std::memory_order_relaxed); }

 private:
  struct Request {
    double t = 0.0;
    Vector x;
  };
  void run();

  Pipeline& p_;
  Frame& frame_;
  InputWatch input_;
  PointSet work_;  // the tracker's own point set, on the acquisition thread
  rt::TripleBuffer<Request> requests_;
  rt::TripleBuffer<Measurement> results_;
  std::atomic<std::uint32_t> kicks_{0};
  std::atomic<bool> quit_{false};
  std::atomic<long> done_{0};
  std::thread thread_;
};

}  // namespace softservo::host
