// softservo/observer.hpp — a component that watches the run: telemetry,
// dashboards, recorders. The control loop hands it a read-only view of every
// cycle; it can neither change a signal nor command a robot.
//
// An observer is declared in the pipeline file as an `[[observers]]` table
// (`plugin = "..."` plus its parameters), any number of them, and runs in
// file order. The options `run --video`, `--snapshot`, `--record` and
// `--display` append such tables (the `media.*` observers) after the
// file's own.
//
// Threading and real time:
//   * Every hook is called from the control thread, in the cycle's record
//     stage: after this cycle's command was sent to the robots and its log
//     row written, before the simulated world advances. A slow observer
//     delays the next cycle, never the command of this one, and its time
//     counts in the cycle's (summary.json's cycle_time_us and overruns).
//   * on_cycle() is a [loop] call (component.hpp): it must be quick (well
//     under the period), must not block on I/O or a lock another thread can
//     hold for long, and must not allocate on its steady path (after the
//     first cycle, and once the sizes of frame / overlay are stable). Work
//     that is slow or allocates (serialising, publishing, encoding, writing a
//     file) belongs on the observer's own thread, fed through a bounded
//     buffer preallocated in on_start(). When that buffer is full:
//       - in wall-clock time (Context::clock == Clock::Wall) drop the sample
//         and count it: waiting would make the cycle late;
//       - in virtual time (Clock::Virtual) the observer may instead wait for
//         room: no deadline exists, the wait costs wall time only, and a
//         recording of a simulated run then loses nothing.
//     Conformance checks no-alloc on the calling thread only.
//   * on_start() and on_finish() may allocate and block briefly (connect,
//     flush, write a file). on_start() runs after the robots started and
//     before the first command; on_finish() after every robot was brought
//     to rest.
//
// Failure: an observer is never allowed to endanger the robot. An exception
// out of any hook disables that observer for the rest of the run: the host
// prints one line `warning: [observers[i]] (NAME) disabled: WHAT` on stderr
// and gives it no further call (not even on_finish); the run and the other
// observers go on (the way a failed ros2_control broadcaster or a GStreamer
// tee branch leave the controllers running). Throwing is also how an
// observer whose own output failed (a full disk) says so. Nothing an
// observer does changes the run's outcome, its log or summary.json. A
// constructor that throws is a configuration error, as for every kind,
// before anything runs.
//
// Since API minor 3; minor 8 adds the overlay in on_start and on_finish.
#pragma once

#include "softservo/camera.hpp"
#include "softservo/component.hpp"

namespace softservo {

// What the loop is doing, as an observer sees it.
enum class RunState {
  Initialising,  // before the first cycle, and while the estimator explores (Estimator::exploring)
  Controlling,   // the control law drives the robots
  Holding,       // the robots are held at rest (converged, settling)
  Stopped,       // on_finish: the run has ended; ObserverView::stop_reason says why
};
// "initialising", "controlling", "holding", "stopped".
const char* to_string(RunState s);

// One cycle as the loop saw it. Every reference is valid during the call
// only; copy what you keep. Sizes are fixed for the whole run (m, k).
struct ObserverView {
  double t;    // loop time, s
  long cycle;  // cycle index n (0, 1, ...); -1 in on_start
  RunState state;
  // on_finish: summary.json's stop_reason ("converged", "timeout",
  // "interrupted", "fault: ..."); "" before. Never null.
  const char* stop_reason;
  VectorCRef eta;          // η, R^m
  VectorCRef error;        // Δη = η − η*, R^m
  VectorCRef target;       // η*, R^m
  VectorCRef u;            // the velocity sent to the robots this cycle, R^m (zero in on_start / on_finish)
  VectorCRef x;            // the robots' coordinates, R^m
  MatrixCRef jacobian;     // Â, the estimator's current estimate, m × m
  VectorCRef p;            // the control law's internal state (eq. 11), R^m
  double energy;           // H, the law's energy (eq. 13) or its own Lyapunov value
  const PointSet& points;  // the tracked points s (k points, with validity)
  // The camera's current frame (its index tells a new one from a repeat).
  // Only when wants_frame() (otherwise null); null too without a camera.
  const Frame* frame;
  // The host's overlay (tracked points, targets, time and error drawn over
  // the frame, or over a blank canvas without a camera), BGR 8-bit. Only
  // when wants_overlay(): in on_start and on_finish (the first and the last
  // picture of the run, API minor 8), and in on_cycle only on cycles with a
  // new camera frame (without a camera, 30 times per second of loop time);
  // null otherwise. One image drawn once per cycle for every observer that
  // asks: all of them show the same moments.
  const cv::Mat* overlay;
};

class Observer : public Component {
 public:
  ~Observer() override;

  // Asked once, before on_start. Wanting the frame (or the overlay, which is
  // drawn from it) keeps the camera and tracker in the control thread in
  // wall-clock runs, so ask only when you use it.
  virtual bool wants_frame() const { return false; }
  virtual bool wants_overlay() const { return false; }

  // Before the first cycle (state Initialising, cycle -1). May allocate,
  // connect and throw (which disables this observer, see above).
  virtual void on_start(const ObserverView& /*view*/) {}
  // [loop] After every cycle, the last one included.
  virtual void on_cycle(const ObserverView& view) = 0;
  // After the run, with state Stopped and the stop reason. May block
  // briefly to flush what is queued.
  virtual void on_finish(const ObserverView& /*view*/) {}
};

}  // namespace softservo
