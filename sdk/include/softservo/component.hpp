// softservo/component.hpp — what every component is, how it is described, and
// what the host hands it at construction.
//
// Lifecycle (the same for every kind, after ros2_control):
//   construct(Context)  — read parameters, allocate everything; may throw
//                         ConfigError / Error. Not in the control loop.
//   start-like call     — kind-specific (Camera::start, Tracker::init,
//                         Estimator::reset, Controller::reset, Robot::start,
//                         World::start, Observer::on_start); may allocate
//                         and throw.
//   loop calls          — marked "[loop]" in each header: must not throw, must
//                         not allocate on the heap, must not block beyond the
//                         documented bound.
//   acquisition calls   — marked "[acquire]" (Camera::grab, Tracker::track):
//                         the host runs them on its acquisition thread in
//                         wall-clock runs, so the control thread never waits
//                         on them. Must not throw or block beyond the bound;
//                         may allocate transiently inside the library they
//                         wrap (OpenCV's pyramids, a video decoder), but must
//                         return every byte within the call: no net growth.
//   destruct            — must release everything; never throws.
#pragma once

#include "softservo/kinds.hpp"
#include "softservo/params.hpp"
#include "softservo/types.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace softservo {

// The kind's name (its row of softservo/kinds.hpp: "feature"), or "?" for a
// value no row has.
const char* to_string(Kind k);

// Everything the host tells a component at construction.
struct Context {
  Params params;           // resolved values of the declared parameters
  std::string instance;    // where it sits in the pipeline, e.g. "features[1]"
  std::string base_dir;    // directory of the pipeline file (for relative paths)
  double period = 0.004;   // control period δt, s
  std::uint64_t seed = 1;  // task seed; derive per-component streams from it
  World* world = nullptr;  // the [world] of this pipeline, or nullptr; the host keeps it
                           // alive as long as this component exists (destructor included)
  // Features only: how many points the `points` key selects.
  int feature_points = 0;
  // Feature / estimator / controller: m, the task dimension (how many
  // feature values η has).
  int task_dim = 0;
  // [estimator] only: built for `softservo identify` (identifiable.hpp), so
  // the parameters that identification produces may be missing.
  bool identifying = false;
  // Estimator / controller / observer: n, the robot dimension (how many
  // coordinates x and u have; the robots' DOFs summed). Â is m × n with
  // m ≥ n. 0 from a host older than API minor 6, which only ran m = n: read
  // it through robot_coordinates(). Since API minor 6.
  int robot_dim = 0;

  // n, or m where the host did not say (API minor < 6: Â was square).
  int robot_coordinates() const { return robot_dim > 0 ? robot_dim : task_dim; }
};

// Base of every component. Not copyable: components own resources.
class Component {
 public:
  Component() = default;
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;
  virtual ~Component();

  // Extra per-cycle log columns (e.g. a simulator's contact force). Names are
  // asked once before the first cycle; values are written every cycle into a
  // buffer of that many entries. [loop] for log_values.
  virtual std::vector<std::string> log_columns() const { return {}; }
  virtual void log_values(VectorRef /*out*/) const {}
};

// The description a library exports for each component. Built with
// describe<T>() in plugin.hpp.
struct ComponentInfo {
  Kind kind = Kind::Feature;
  std::string name;         // unique across all loaded libraries, e.g. "point"
  std::string version;      // semantic version of the component
  std::string description;  // one line
  std::vector<ParamSpec> params;
  // Free-form properties other tools rely on, e.g. "passive" for a control
  // law whose energy H never increases with an exact Â (checked by
  // conformance), "needs-world" for sim components.
  std::vector<std::string> traits;
  // Makes an instance. May throw ConfigError / Error; never returns null.
  std::function<std::unique_ptr<Component>(const Context&)> make;
};

}  // namespace softservo
