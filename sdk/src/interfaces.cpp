// Out-of-line virtual destructors: they anchor each interface's vtable and
// type information in the SDK library, so host and plugins agree on them.
#include "softservo/angles.hpp"
#include "softservo/camera.hpp"
#include "softservo/controller.hpp"
#include "softservo/deferred_pixels.hpp"
#include "softservo/estimator.hpp"
#include "softservo/fault_target.hpp"
#include "softservo/feature.hpp"
#include "softservo/identifiable.hpp"
#include "softservo/input_fault.hpp"
#include "softservo/observer.hpp"
#include "softservo/pick_window.hpp"
#include "softservo/robot.hpp"
#include "softservo/tracker.hpp"
#include "softservo/workspace.hpp"
#include "softservo/world.hpp"

#include <limits>

namespace softservo {

Component::~Component() = default;
Camera::~Camera() = default;
Tracker::~Tracker() = default;
Feature::~Feature() = default;
Estimator::~Estimator() = default;
Controller::~Controller() = default;
Robot::~Robot() = default;
World::~World() = default;
Observer::~Observer() = default;
FaultTarget::~FaultTarget() = default;
Identifiable::~Identifiable() = default;
Relearnable::~Relearnable() = default;
DeferredPixels::~DeferredPixels() = default;
PixelFree::~PixelFree() = default;
InputFault::~InputFault() = default;
PickWindow::~PickWindow() = default;
AngleCoordinates::~AngleCoordinates() = default;
Workspace::~Workspace() = default;

const Matrix& empty_matrix() {
  static const Matrix m;
  return m;
}
const Vector& empty_vector() {
  static const Vector v;
  return v;
}

double Robot::max_velocity() const { return std::numeric_limits<double>::infinity(); }

const char* to_string(RunState s) {
  switch (s) {
    case RunState::Initialising:
      return "initialising";
    case RunState::Controlling:
      return "controlling";
    case RunState::Holding:
      return "holding";
    case RunState::Stopped:
      return "stopped";
  }
  return "?";
}

const char* to_string(Clock c) { return c == Clock::Wall ? "wall" : "virtual"; }

const char* to_string(Kind k) {
  // Every name in the table is a NUL-terminated literal.
  const KindRow* row = find_kind(k);
  return row ? row->name.data() : "?";
}

}  // namespace softservo
