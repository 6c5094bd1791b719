// The pipeline file after parsing, overrides, validation and defaults: what
// the host builds a pipeline from. Plain data; no TOML types leak out.
#pragma once

#include "config/source_location.hpp"
#include "softservo/component.hpp"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace softservo::host {

struct RegisteredComponent;

// One component table ([estimator], [[features]] element, ...).
struct ComponentConfig {
  std::string table;   // "estimator", "features[0]", "robots[1]", ...
  std::string plugin;  // component name
  Kind kind = Kind::Feature;
  const RegisteredComponent* component = nullptr;
  Params params;                                   // validated, defaults filled
  SourceLoc where;                                 // the table itself
  std::map<std::string, SourceLoc> key_locations;  // parameter name -> where its value is
  SourceLoc locate(const std::string& key) const {
    auto it = key_locations.find(key);
    return it == key_locations.end() ? where : it->second;
  }
};

// One table as the resolver validated it (host table or component): its
// declarations, its values and where each value is written. The checks that
// need m (config/per_coordinate_check.hpp) run over these.
struct ResolvedTable {
  std::string what;  // as messages name it: "[safety]", "[controller] (passivity)"
  std::vector<ParamSpec> specs;
  Params params;
  std::map<std::string, SourceLoc> key_locations;
  SourceLoc where;  // the table itself
  SourceLoc locate(const std::string& key) const {
    auto it = key_locations.find(key);
    return it == key_locations.end() ? where : it->second;
  }
};

// The host's keys of a [[features]] table.
struct FeatureHostSettings {
  std::vector<int> points;     // indices into s
  std::vector<double> target;  // η* block
};

struct FeatureConfig : ComponentConfig {
  std::vector<int> points;     // indices into s (host key `points`)
  std::vector<double> target;  // η* block (host key `target`)
};

// The host's own tables. Each member's initialiser is its key's default, the
// one place it is written: config/host_tables.cpp declares the keys over
// these members (SettingsSpec::defaulted) with their ranges, units and
// meanings, which `softservo inspect task` (safety, filter, realtime,
// faults, plugins) prints.

// [task]
struct TaskSettings {
  // A run has at most kMaxCycles cycles (duration / period): 11 h at 4 ms,
  // 1000 s at the shortest period kMinPeriod (10 kHz). The cap bounds the
  // run's time and its log.csv (one row per cycle); a longer task is split
  // into several runs.
  static constexpr double kMinPeriod = 1e-4;
  static constexpr double kMaxCycles = 1e7;

  std::string name = "task";
  double period = 0.004;
  double duration = 120.0;
  std::vector<double> tolerance{1.0};  // one per η coordinate, or one for all
  double settle = 0.5;
  double max_explore_time = 60.0;  // s the estimator's initialisation phase may last
  std::uint64_t seed = 1;
};

// [safety] — limits enforced between the law and the robots.
struct SafetySettings {
  std::vector<double> max_velocity;      // per task coordinate, or one for all; empty = none
  double max_invalid_time = 1.0;         // s the used points may stay invalid before a fault stop
  double max_condition = 1e8;            // condition number of Â beyond which the run stops
  std::vector<double> max_acceleration;  // per task coordinate, or one for all; empty = none
  std::vector<double> box_min, box_max;  // task-space box on x, per coordinate or one for all; empty = none
  double explore_speed_factor = 3.0;  // control: ‖u‖ ≤ this × the largest ‖u‖ of the test motions; 0 = off
  double explore_speed_condition = 100.0;  // ...on the cycles whose cond(Â) is at least this
};

// [progress] — the progress monitor (run/progress_monitor.hpp): does the
// commanded motion reduce the error as Â predicts?
struct ProgressSettings {
  bool enabled = true;
  double window = 1.0;      // s of control phase judged at once
  double max_ratio = 10.0;  // measured / predicted change of η outside [1/max_ratio, max_ratio]: a bad window
  double min_signal = 2.0;  // judged only when the prediction exceeds this × the noise of η
  double min_decrease =
      0.0;              // a window whose mean error fell by more than this fraction of the one before made progress
  int patience = 2;     // bad windows in a row before acting
  int max_actions = 3;  // actions (relearn, lower gain) before the fault
  double gain_factor = 0.5;  // each action multiplies the law's command by this
  // Persistent excitation under noise (run/dither.hpp).
  double dither = 0.3;             // amplitude per coordinate: this × the test motions' largest |u_i|; 0 = off
  double dither_frequency = 0.25;  // Hz, coordinate i at f (1 + i/2)
  double dither_noise = 0.25;      // on while the noise of η exceeds this many tolerances
  double dither_stall = 0.1;       // ... and a window's mean error fell by less than this fraction
};

// [realtime] — how the wall-clock loop asks the OS for determinism.
struct RealtimeSettings {
  int priority = 0;                // SCHED_FIFO priority of the control thread, 0 = leave the policy alone
  int cpu = -1;                    // CPU the control thread is pinned to, -1 = any
  bool lock_memory = false;        // mlockall(MCL_CURRENT | MCL_FUTURE)
  bool acquisition_thread = true;  // wall clock: camera + tracker on their own thread
  long timer_slack_ns = 1;         // timer slack of the control thread (prctl), 0 = leave the thread's default
  long spin_us = 0;                // busy-wait the last spin_us before each deadline (realtime/deadline_sleep.hpp)
};

// [filter] — the optional low-pass filter on the tracked points s
// (run/point_filter.hpp): the paper filters its observations before Broyden.
struct FilterSettings {
  bool enabled = false;
  double cutoff_hz = 0.0;  // 0 = the default: exactly one period of lag
};

// One [[faults]] entry: something that goes wrong on purpose, mid-run.
struct FaultSpec {
  std::string type;            // hide_marker | drop_frames | camera_roll | nan | stiffness | kill_robot_server
  double at = 1.0;             // s, loop time at which it happens
  int cycles = 1;              // hide_marker / drop_frames: how many cycles (-1: to the end)
  std::vector<int> points{0};  // hide_marker: which tracked points
  double value = 0.0;          // camera_roll: degrees; stiffness: factor
  std::vector<double> center;  // camera_roll: pixel it turns about (empty: image centre)
  std::string signal = "u";    // nan: x | s | eta | A | u
  int robot = 0;               // kill_robot_server: index into [[robots]]
  SourceLoc where;             // the table, for errors found once components exist
};

// [plugins]
struct PluginsSettings {
  Strings paths;  // extra plugin directories
};

struct PipelineConfig {
  std::string path;      // the pipeline file
  std::string base_dir;  // its directory
  TaskSettings task;
  SafetySettings safety;
  RealtimeSettings realtime;
  FilterSettings filter;
  ProgressSettings progress;
  std::vector<FaultSpec> faults;
  std::vector<std::string> plugin_paths;  // [plugins] paths
  std::optional<ComponentConfig> world;
  std::optional<ComponentConfig> camera;
  ComponentConfig tracker;
  std::vector<FeatureConfig> features;
  ComponentConfig estimator;
  ComponentConfig controller;
  std::vector<ComponentConfig> robots;
  std::vector<ComponentConfig> observers;  // [[observers]], in file order; may be empty
  std::string resolved_toml;               // the whole pipeline, overrides applied, defaults filled
  std::vector<ResolvedTable> tables;       // every table validated, in file order of the kinds
  // One "warning: file:line:col: ..." line each (e.g. a deprecated key name);
  // the command prints them once.
  std::vector<std::string> warnings;
};

}  // namespace softservo::host
