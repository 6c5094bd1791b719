// softservo/workspace.hpp — the box a robot's coordinates stay inside, as the
// robot itself knows it. Since the API minor of version.hpp's list that names
// "workspace".
//
// A robot declares its speed through Robot::max_velocity(). Where its
// coordinates may go it declares through this second interface, found by
// dynamic_cast on the loaded robot (its type information lives in the SDK
// library), as Relearnable and AngleCoordinates are:
//
//   class MyStage final : public softservo::Robot, public softservo::Workspace {
//     void workspace(softservo::VectorRef lo, softservo::VectorRef hi) const noexcept override {
//       lo[0] = min_angle_; hi[0] = max_angle_;
//     }
//   };
//
// What the box means: per coordinate (dof() entries, the units of read()),
// lo ≤ x ≤ hi holds from construction on, and the robot refuses (Status::fault,
// held at rest) a command that would take x outside it — a stage's angle
// limits, the reach of an arm. ±infinity says "no bound" for a coordinate.
//
// What the host does: the `[safety]` box of the robot's coordinates is the
// intersection of `box_min`/`box_max` (when the pipeline sets them) and this
// box, so a command that would leave it within one period stops the run
// before the robot sees it (docs/architecture.md §1, the guard). A robot that
// does not implement the interface (every robot built before this minor)
// declares no workspace: only the pipeline's box applies. Conformance checks
// that a declared box is well formed, constant, holds the robot's start and
// that the robot stays inside it (robot check `workspace`).
#pragma once

#include "softservo/types.hpp"

namespace softservo {

class Workspace {
 public:
  virtual ~Workspace();

  // The lower and upper corner, dof() entries each (the host sizes them);
  // lo_i ≤ hi_i, neither NaN. Asked after construction, before start();
  // constant for the robot's life.
  virtual void workspace(VectorRef lo, VectorRef hi) const noexcept = 0;
};

}  // namespace softservo
