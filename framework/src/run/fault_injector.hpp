// Fault injection ([[faults]] in the pipeline file): things going wrong on
// purpose, mid-run, so that the safety layer and the recovery paths can be
// tested the way they will be needed.
//
// The host makes the faults that need nothing from a component itself:
//   hide_marker   points marked invalid for `cycles` cycles (as an occlusion would)
//   drop_frames   no new measurement for `cycles` cycles (the points are held, stale)
//   camera_roll   every image point turned by `value` degrees about `center`
//                 from then on (a camera bumped about its optical axis)
//   nan           one NaN written into x, s, eta, A or u
// and offers the others to the components that declare them (FaultTarget):
//   stiffness          the world's object gets `value` times stiffer
//   camera_roll        a camera/world that can roll itself does it for real
//   kill_robot_server  robots[robot]'s server process dies
// Everything is checked in configure(), before the first command.
#pragma once

#include "config/pipeline_config.hpp"
#include "run/cycle_signals.hpp"
#include "run/pipeline.hpp"
#include "softservo/fault_target.hpp"

#include <Eigen/Core>

#include <vector>

namespace softservo::host {

// The named points of the cycle where faults are written into its signals.
enum class Probe {
  Measured,    // after the measure stage: x, and s when it is fresh
  Featured,    // after the features: η
  Estimated,   // after the estimator: Â
  Controlled,  // after the control law: u
};

class FaultInjector {
 public:
  // Throws Error (naming the fault's table) when a fault cannot be made in
  // this pipeline: a point index >= k, a component fault nobody supports.
  void configure(const std::vector<FaultSpec>& faults, Pipeline& p, int k);
  bool empty() const { return faults_.empty(); }

  // [loop] Start of cycle n at loop time t: arms the faults whose time has
  // come and fires the component faults. Returns false with `why` filled
  // (allocates: fault path) if a component could not make its fault.
  bool begin_cycle(double t, std::string& why);

  // [loop] This cycle gets no new measurement.
  bool frame_dropped() const { return drop_now_; }
  // [loop] Writes what is armed this cycle into the signals of `probe`.
  void at(Probe probe, CycleSignals& sig) const;

  // What happened so far, for the log line at the end.
  int fired() const { return fired_; }

 private:
  // After the tracker: hides points, rolls the image, NaN into s.
  void apply_to_points(PointSet& s) const;
  // NaN into a vector signal ("x", "eta", "u") or Â, when armed this cycle.
  void apply(const char* signal, VectorRef v) const;
  void apply_to_jacobian(MatrixRef A) const;

  struct Active {
    FaultSpec spec;
    FaultTarget* target = nullptr;  // component that makes it, or nullptr (the host)
    bool started = false;
    long remaining = 0;  // cycles left (hide/drop), -1 = forever
  };
  std::vector<Active> faults_;
  int fired_ = 0;
  // This cycle's state, computed in begin_cycle().
  bool drop_now_ = false;
  std::vector<std::uint8_t> hide_now_;  // k
  const char* nan_now_ = nullptr;       // signal that gets its NaN this cycle
  bool roll_active_ = false;
  Eigen::Matrix2d roll_ = Eigen::Matrix2d::Identity();
  Eigen::Vector2d center_ = Eigen::Vector2d::Zero();
};

}  // namespace softservo::host
