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
#include "softservo/log.hpp"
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

// How the run's loop time relates to real time (`softservo run --clock`).
// Since API minor 8.
enum class Clock {
  Virtual,  // loop time advances one period per cycle, as fast as the CPU allows: no deadline exists
  Wall,     // one cycle per period of real time: a late cycle misses its deadline
};
const char* to_string(Clock c);  // "virtual", "wall"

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
  // The component's channel to the host's log, prefixed "[INSTANCE] (NAME) "
  // (softservo/log.hpp; API minor 7). Copy it into the component: its
  // messages are [loop]-safe.
  Logger log;
  // Since API minor 8 (after every older field, so a plugin built for an
  // older minor reads the fields it knows where they always were):
  // the run's clock. In virtual time a component may wait for its own work
  // (an observer for its writer) without costing the run anything but wall
  // time; in wall-clock time it must not.
  Clock clock = Clock::Virtual;
  // The directory the run writes its outputs into (`run --out`); empty when
  // it writes none (`validate`, a run without files). A component that
  // writes files of its own resolves a relative path against it.
  std::string out_dir;

  // Since API minor 9 (after Context::out_dir, for the same reason):
  // estimator / controller / observer: n, the robot dimension (how many
  // coordinates x and u have; the robots' DOFs summed). Â is m × n with
  // m ≥ n. 0 from a host older than API minor 9, which only ran m = n: read
  // it through robot_coordinates().
  int robot_dim = 0;

  // Since the API minor of angle coordinates (version.hpp; after
  // Context::robot_dim, for the same reason): estimator / controller /
  // observer: the period of each of the m coordinates of η — 2π for an angle,
  // π for an axis orientation, 0 for an ordinary value (softservo/angles.hpp).
  // A difference of two η values a component takes itself is
  // wrapped_difference(a, b, eta_periods). Empty from an older host, and for
  // the other kinds: then no coordinate is an angle.
  Vector eta_periods;

  // n, or m where the host did not say (API minor < 9: Â was square).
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
