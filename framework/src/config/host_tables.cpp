#include "config/host_tables.hpp"

#include "softservo/error.hpp"
#include "softservo/settings.hpp"

#include <fmt/format.h>

namespace softservo::host {

namespace {

// Each host table is a settings struct of pipeline_config.hpp, declared once:
// the struct's member initialisers are the defaults (defaulted()), the
// declarations here their ranges, units and meanings. `softservo inspect
// TABLE` prints them; docs/architecture.md §4 refers to that page.
const SettingsSpec<TaskSettings>& task_spec() {
  using S = TaskSettings;
  static const auto spec = [] {
    SettingsSpec<S> s;
    s.defaulted("name", &S::name).doc("name of the task, copied to the summary");
    s.defaulted("period", &S::period).range(S::kMinPeriod, 1.0).unit("s").doc("control period δt (the paper: 4 ms)");
    s.defaulted("duration", &S::duration)
        .above(0.0)
        .unit("s")
        .doc("give up (stop_reason = \"timeout\") after this much loop time; at most 10^7 periods");
    s.defaulted("tolerance", &S::tolerance)
        .per_coordinate()
        .above(0.0)
        .unit("feature units")
        .doc("per η coordinate (or one for all): |Δη_i| below it counts as reached");
    s.defaulted("settle", &S::settle)
        .at_least(0.0)
        .unit("s")
        .doc(
            "the window over which convergence is judged: its mean |Δη_i| below tolerance, and no sample beyond "
            "tolerance + 4σ of the measured noise (without noise: every |Δη_i| below tolerance this long)");
    s.defaulted("max_explore_time", &S::max_explore_time)
        .above(0.0)
        .unit("s")
        .doc(
            "the estimator's initialisation phase (test motions) may last this long; an estimator still exploring "
            "after it stops the run (fault)");
    s.defaulted("seed", &S::seed)
        .at_least(0)
        .doc("seed of every random stream (noise, random Â(0)); same seed, same run");
    return s;
  }();
  return spec;
}

// Absent limits stay empty vectors: "none".
const SettingsSpec<SafetySettings>& safety_spec() {
  using S = SafetySettings;
  static const auto spec = [] {
    SettingsSpec<S> s;
    s.field("max_velocity", &S::max_velocity)
        .optional()
        .per_robot_coordinate()
        .above(0.0)
        .unit("x units/s")
        .doc("per robot coordinate (or one for all): |u_i| is clipped to it, direction kept");
    s.defaulted("max_invalid_time", &S::max_invalid_time)
        .at_least(0.0)
        .unit("s")
        .doc("the robots are held while a used point is invalid; after this long the run stops");
    s.defaulted("max_condition", &S::max_condition)
        .above(1.0)
        .doc("a condition number of Â above this stops the run (fault)");
    s.field("max_acceleration", &S::max_acceleration)
        .optional()
        .per_robot_coordinate()
        .above(0.0)
        .unit("x units/s²")
        .doc("per robot coordinate (or one for all): the change of u per period is limited to it × δt");
    s.field("box_min", &S::box_min)
        .optional()
        .per_robot_coordinate()
        .unit("x units")
        .doc(
            "box of the robot coordinates x, lower corner: a command that would take x below it within one period is a "
            "fault");
    s.field("box_max", &S::box_max)
        .optional()
        .per_robot_coordinate()
        .unit("x units")
        .doc(
            "box of the robot coordinates x, upper corner: a command that would take x above it within one period is a "
            "fault");
    s.defaulted("explore_speed_factor", &S::explore_speed_factor)
        .at_least(0.0)
        .doc(
            "in the control phase ‖u‖ is at most this × the largest ‖u‖ of the estimator's initialisation phase "
            "(its test motions), direction kept: a near-singular Â cannot drive faster than the motions it was "
            "learned from; 0 = off, and no bound for an estimator without that phase");
    s.defaulted("explore_speed_condition", &S::explore_speed_condition)
        .at_least(1.0)
        .doc(
            "explore_speed_factor bounds u on the cycles whose cond(Â) is at least this (a well-conditioned Â "
            "drives at the law's own speed)");
    return s;
  }();
  return spec;
}

const SettingsSpec<FilterSettings>& filter_spec() {
  using S = FilterSettings;
  static const auto spec = [] {
    SettingsSpec<S> s;
    s.defaulted("enabled", &S::enabled).doc("low-pass filter the tracked points s before the features");
    s.defaulted("cutoff_hz", &S::cutoff_hz)
        .at_least(0.0)
        .unit("Hz")
        .doc("first-order cut-off; 0 = ln2/(2π δt), exactly one period of lag (27.6 Hz at 4 ms)");
    return s;
  }();
  return spec;
}

const SettingsSpec<ProgressSettings>& progress_spec() {
  using S = ProgressSettings;
  static const auto spec = [] {
    SettingsSpec<S> s;
    s.defaulted("enabled", &S::enabled)
        .doc("watch whether the commanded motion reduces the error as Â predicts, and act when it does not");
    s.defaulted("window", &S::window)
        .above(0.0)
        .unit("s")
        .doc(
            "control-phase time judged at once: the change of η Â predicted (Σ Â δx) against the measured one, by "
            "their least-squares slope over the window's samples");
    s.defaulted("max_ratio", &S::max_ratio)
        .above(1.0)
        .doc(
            "a window whose measured change is more than this factor larger or smaller than predicted is bad (an "
            "opposite sign always is)");
    s.defaulted("min_signal", &S::min_signal)
        .at_least(0.0)
        .doc(
            "a window is judged only when its predicted change exceeds this × the noise of η (the slope's noise is "
            "then below 1/min_signal)");
    s.defaulted("min_decrease", &S::min_decrease)
        .range(0.0, 1.0)
        .doc(
            "a window whose mean error (in tolerances) fell by this fraction of the window before's made progress and "
            "is never bad, whatever Â predicted");
    s.defaulted("patience", &S::patience)
        .range(1, 1000)
        .doc(
            "bad windows in a row, the error not decreasing, before the monitor acts: it asks the estimator to "
            "learn Â again (its test motions) and lowers the gain");
    s.defaulted("max_actions", &S::max_actions)
        .range(0, 100)
        .doc("actions before the run stops on the fault \"no progress\" (robots held)");
    s.defaulted("gain_factor", &S::gain_factor)
        .range_open_closed(0.0, 1.0)
        .doc("each action multiplies the control law's command by this (1 = the gain is never lowered)");
    s.defaulted("dither", &S::dither)
        .range(0.0, 1.0)
        .doc(
            "persistent excitation under noise: a sinusoid added to the law's command, per coordinate this × the "
            "largest |u| of the test motions, where the law moves that coordinate slower; 0 = off");
    s.defaulted("dither_frequency", &S::dither_frequency)
        .above(0.0)
        .unit("Hz")
        .doc("the dither's frequency: robot coordinate i at this × (1 + i/2)");
    s.defaulted("dither_noise", &S::dither_noise)
        .at_least(0.0)
        .doc(
            "the dither runs only while the noise of η (median of second differences of fresh samples) exceeds "
            "this many tolerances: without noise the motion alone teaches Â");
    s.defaulted("dither_stall", &S::dither_stall)
        .range(0.0, 1.0)
        .doc(
            "... and while the run stalls: the mean error of a progress window fell by less than this fraction of "
            "the window before's (a run that converges briskly gets no dither)");
    return s;
  }();
  return spec;
}

const SettingsSpec<RealtimeSettings>& realtime_spec() {
  using S = RealtimeSettings;
  static const auto spec = [] {
    SettingsSpec<S> s;
    s.defaulted("priority", &S::priority)
        .range(0, 99)
        .doc(
            "wall clock: SCHED_FIFO priority of the control thread (0 = normal scheduling); a warning if not "
            "permitted");
    s.defaulted("cpu", &S::cpu)
        .range(-1, 1023)
        .doc("wall clock: pin the control thread to this CPU (-1 = any); a warning if not permitted");
    s.defaulted("lock_memory", &S::lock_memory)
        .doc("wall clock: mlockall() so the loop never waits for a page fault; a warning if not permitted");
    s.defaulted("acquisition_thread", &S::acquisition_thread)
        .doc(
            "wall clock: camera and tracker run on their own thread; the loop takes the newest points without waiting");
    s.defaulted("timer_slack_ns", &S::timer_slack_ns)
        .range(0, 1'000'000)
        .unit("ns")
        .doc(
            "wall clock: timer slack of the control thread, how late the kernel may wake it (0 = the thread's "
            "default, 50 us on Linux)");
    s.defaulted("spin_us", &S::spin_us)
        .range(0, 1'000'000)
        .unit("us")
        .doc(
            "wall clock: sleep until spin_us before each cycle's deadline, then busy-wait; costs spin_us of CPU per "
            "period");
    return s;
  }();
  return spec;
}

const SettingsSpec<FaultSpec>& fault_settings_spec() {
  using S = FaultSpec;
  static const auto spec = [] {
    SettingsSpec<S> s;
    s.field("type", &S::type)
        .required()
        .one_of({"hide_marker", "drop_frames", "camera_roll", "nan", "stiffness", "kill_robot_server"})
        .doc("what goes wrong (see docs/realtime-and-safety.md)");
    s.defaulted("at", &S::at).at_least(0.0).unit("s").doc("loop time at which it happens");
    s.defaulted("cycles", &S::cycles)
        .at_least(-1)
        .doc("hide_marker, drop_frames: for how many control cycles (-1 = to the end of the run)");
    s.defaulted("points", &S::points).at_least(0).doc("hide_marker: the tracked points to hide");
    s.defaulted("value", &S::value)
        .range(-1e6, 1e6)
        .doc("camera_roll: step of the roll in degrees; stiffness: factor on the Young modulus");
    s.field("center", &S::center)
        .optional()
        .size(2)
        .unit("px")
        .doc("camera_roll: the pixel the image turns about (default: the camera's image centre)");
    s.defaulted("signal", &S::signal)
        .one_of({"x", "s", "eta", "A", "u"})
        .doc("nan: the signal a NaN is written into, once");
    s.defaulted("robot", &S::robot)
        .at_least(0)
        .doc("kill_robot_server: index into [[robots]] of the robot whose server dies");
    return s;
  }();
  return spec;
}

const SettingsSpec<PluginsSettings>& plugins_spec() {
  static const auto spec = [] {
    SettingsSpec<PluginsSettings> s;
    s.defaulted("paths", &PluginsSettings::paths)
        .doc("extra plugin directories, searched after --plugin-path and SOFTSERVO_PLUGIN_PATH");
    return s;
  }();
  return spec;
}

const SettingsSpec<FeatureHostSettings>& feature_host_spec() {
  using S = FeatureHostSettings;
  static const auto spec = [] {
    SettingsSpec<S> s;
    s.field("points", &S::points)
        .required()
        .at_least(0)
        .doc("indices of the tracked points this feature uses, in its order");
    s.field("target", &S::target).required().doc("η* for this block, one value per coordinate");
    return s;
  }();
  return spec;
}

}  // namespace

const std::vector<ParamSpec>& task_params() { return task_spec().params(); }
const std::vector<ParamSpec>& safety_params() { return safety_spec().params(); }
const std::vector<ParamSpec>& filter_params() { return filter_spec().params(); }
const std::vector<ParamSpec>& realtime_params() { return realtime_spec().params(); }
const std::vector<ParamSpec>& progress_params() { return progress_spec().params(); }
const std::vector<ParamSpec>& fault_params() { return fault_settings_spec().params(); }
const std::vector<ParamSpec>& plugins_params() { return plugins_spec().params(); }
const std::vector<ParamSpec>& feature_host_params() { return feature_host_spec().params(); }

// What the declarations cannot say: duration / period is the number of
// cycles, and so of log.csv rows; 1e-300 s passed (0, 1] and never ended.
TaskSettings task_settings(const Params& p) {
  TaskSettings t = task_spec().read(p);
  const double cycles = t.duration / t.period;
  if (!(cycles <= TaskSettings::kMaxCycles))
    throw ConfigError("duration", fmt::format("[task] duration = {:g} s at period = {:g} s is {:.3g} cycles, more than "
                                              "the {:g} a run may have (log.csv gets one row per cycle); use at most "
                                              "duration = {:g} s at this period, or a longer period",
                                              t.duration, t.period, cycles, TaskSettings::kMaxCycles,
                                              TaskSettings::kMaxCycles * t.period));
  return t;
}
SafetySettings safety_settings(const Params& p) { return safety_spec().read(p); }
FilterSettings filter_settings(const Params& p) { return filter_spec().read(p); }
RealtimeSettings realtime_settings(const Params& p) { return realtime_spec().read(p); }
ProgressSettings progress_settings(const Params& p) { return progress_spec().read(p); }
FeatureHostSettings feature_host_settings(const Params& p) { return feature_host_spec().read(p); }

FaultSpec fault_spec(const Params& p, const SourceLoc& where) {
  FaultSpec f = fault_settings_spec().read(p);
  f.where = where;
  if (f.type == "stiffness" && !(f.value > 0.0))
    throw LocatedError(where, "[[faults]] stiffness needs value = the factor on the Young modulus (> 0), e.g. 2.0");
  if (f.cycles == 0 && (f.type == "hide_marker" || f.type == "drop_frames"))
    throw LocatedError(where, "[[faults]] " + f.type + " needs cycles >= 1 (or -1 for the rest of the run)");
  return f;
}

const std::vector<TopLevelTable>& top_level_tables() {
  static const std::vector<TopLevelTable> tables{
      {"task", false, true},    {"safety", false, false}, {"plugins", false, false},  {"realtime", false, false},
      {"filter", false, false}, {"faults", true, false},  {"progress", false, false},
  };
  return tables;
}

}  // namespace softservo::host
