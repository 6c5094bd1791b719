// The components of one pipeline, built from a resolved config, with the
// dimensions agreed and checked before the first cycle (the analogue of
// GStreamer's caps negotiation).
#pragma once

#include "config/pipeline_config.hpp"
#include "softservo/camera.hpp"
#include "softservo/controller.hpp"
#include "softservo/estimator.hpp"
#include "softservo/feature.hpp"
#include "softservo/observer.hpp"
#include "softservo/robot.hpp"
#include "softservo/tracker.hpp"
#include "softservo/world.hpp"

#include <memory>
#include <string>
#include <vector>

namespace softservo::host {

class Registry;

struct FeatureSlot {
  std::string table;         // "features[i]"
  std::string feature_name;  // its plugin, e.g. "curvature"
  std::shared_ptr<Feature> feature;
  std::vector<int> points;  // indices into s
  int offset = 0;           // first η coordinate of this block
  int dim = 0;
  Vector s_local;  // gathered points, 2n
  Matrix jac;      // dim × 2n
};

struct RobotSlot {
  std::string table;  // "robots[i]"
  std::shared_ptr<Robot> robot;
  int offset = 0;  // first x coordinate of this robot
  int dof = 0;
};

struct ObserverSlot {
  std::string table;   // "observers[i]"
  std::string plugin;  // its component name, e.g. "ros.telemetry"
  std::shared_ptr<Observer> observer;
};

// One component of a built pipeline, with the table it was configured in.
struct PipelineComponent {
  std::string table;  // "camera", "features[1]", "robots[0]", ...
  Component* component;
};

// What a pipeline is built for: a run, or `softservo identify`, which builds
// the [estimator] with Context::identifying (softservo/identifiable.hpp).
enum class BuildPurpose { Run, Identify };

// What every component is told of the run it is built for
// (Context::clock, Context::out_dir).
struct RunContext {
  Clock clock = Clock::Virtual;
  std::string out_dir;  // the run's output directory; empty: the run writes none
};

struct Pipeline {
  int m = 0;  // task dimension: feature values, η ∈ R^m
  int n = 0;  // robot dimension: the robots' DOFs, x ∈ R^n, n ≤ m
  std::shared_ptr<World> world;
  std::shared_ptr<Camera> camera;
  std::shared_ptr<Tracker> tracker;
  std::vector<FeatureSlot> features;
  std::shared_ptr<Estimator> estimator;
  std::shared_ptr<Controller> controller;
  std::vector<RobotSlot> robots;
  std::vector<ObserverSlot>
      observers;     // [[observers]]; the record stage hands each its view (observe/observer_set.hpp)
  Vector target;     // η*, stacked
  Vector tolerance;  // per coordinate
  // Per η coordinate, the period its feature declares (softservo/angles.hpp:
  // 2π for an angle, π for an axis orientation, 0 for an ordinary value):
  // every difference of η the host takes is wrapped by it.
  Vector periods;

  // Constructs every component, kind by kind in the kinds table's order
  // (softservo/kinds.hpp: the world first, the features before everything
  // that needs m, then the robots — made just before the estimator, which
  // needs their n —, the observers last), and checks: the feature blocks'
  // dimensions sum to m, the robots' DOFs sum to n ≤ m, every target has
  // its block's size, every per-coordinate key has 1 or m (robot keys: n)
  // entries.
  // Errors are LocatedError at the offending key, or PluginError.
  static Pipeline build(const PipelineConfig& cfg, const Registry& registry, BuildPurpose purpose = BuildPurpose::Run,
                        const RunContext& run = {});

  // Every component, in the kinds table's order (arrays in file order), for
  // what treats them all alike: their log columns, the faults they make.
  std::vector<PipelineComponent> components() const;

  // After the tracker's init(): every feature's point index is < k.
  void check_points(const PipelineConfig& cfg, int k) const;
};

}  // namespace softservo::host
