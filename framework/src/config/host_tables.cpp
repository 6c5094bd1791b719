#include "config/host_tables.hpp"

#include "softservo/error.hpp"

#include <algorithm>

namespace softservo::host {

const std::vector<ParamSpec>& task_params() {
  static const std::vector<ParamSpec> specs{
      ParamSpec::text("name").def("task").doc("name of the task, copied to the summary"),
      ParamSpec::number("period").def(0.004).range_open_closed(0.0, 1.0).unit("s")
          .doc("control period δt (the paper: 4 ms)"),
      ParamSpec::number("duration").def(120.0).above(0.0).unit("s")
          .doc("give up (stop_reason = \"timeout\") after this much loop time"),
      ParamSpec::numbers("tolerance").def(Doubles{1.0}).scalar_ok().above(0.0).unit("feature units")
          .doc("per η coordinate (or one for all): |Δη_i| below it counts as reached"),
      ParamSpec::number("settle").def(0.5).at_least(0.0).unit("s")
          .doc("every |Δη_i| must stay below its tolerance this long to count as converged"),
      ParamSpec::integer("seed").def(std::int64_t{1}).at_least(0)
          .doc("seed of every random stream (noise, random Â(0)); same seed, same run"),
  };
  return specs;
}

const std::vector<ParamSpec>& safety_params() {
  static const std::vector<ParamSpec> specs{
      ParamSpec::numbers("max_velocity").optional().scalar_ok().above(0.0).unit("x units/s")
          .doc("per task coordinate (or one for all): |u_i| is clipped to it, direction kept"),
      ParamSpec::number("max_invalid_time").def(1.0).at_least(0.0).unit("s")
          .doc("the robots are held while a used point is invalid; after this long the run stops"),
      ParamSpec::number("max_condition").def(1e8).above(1.0)
          .doc("a condition number of Â above this stops the run (fault)"),
      ParamSpec::numbers("max_acceleration").optional().scalar_ok().above(0.0).unit("x units/s²")
          .doc("per task coordinate (or one for all): the change of u per period is limited to it × δt"),
      ParamSpec::numbers("box_min").optional().scalar_ok().unit("x units")
          .doc("task-space box, lower corner: a command that would take x below it within one period is a fault"),
      ParamSpec::numbers("box_max").optional().scalar_ok().unit("x units")
          .doc("task-space box, upper corner: a command that would take x above it within one period is a fault"),
  };
  return specs;
}

const std::vector<ParamSpec>& filter_params() {
  static const std::vector<ParamSpec> specs{
      ParamSpec::boolean("enabled").def(false).doc("low-pass filter the tracked points s before the features"),
      ParamSpec::number("cutoff_hz").def(0.0).at_least(0.0).unit("Hz")
          .doc("first-order cut-off; 0 = ln2/(2π δt), exactly one period of lag (27.6 Hz at 4 ms)"),
  };
  return specs;
}

const std::vector<ParamSpec>& realtime_params() {
  static const std::vector<ParamSpec> specs{
      ParamSpec::integer("priority").def(std::int64_t{0}).range(0, 99)
          .doc("wall clock: SCHED_FIFO priority of the control thread (0 = normal scheduling); a warning if not permitted"),
      ParamSpec::integer("cpu").def(std::int64_t{-1}).range(-1, 1023)
          .doc("wall clock: pin the control thread to this CPU (-1 = any); a warning if not permitted"),
      ParamSpec::boolean("lock_memory").def(false)
          .doc("wall clock: mlockall() so the loop never waits for a page fault; a warning if not permitted"),
      ParamSpec::boolean("acquisition_thread").def(true)
          .doc("wall clock: camera and tracker run on their own thread; the loop takes the newest points without waiting"),
      ParamSpec::integer("timer_slack_ns").def(std::int64_t{1}).range(0, 1'000'000).unit("ns")
          .doc("wall clock: timer slack of the control thread, how late the kernel may wake it (0 = the thread's default, "
               "50 us on Linux)"),
      ParamSpec::integer("spin_us").def(std::int64_t{0}).range(0, 1'000'000).unit("us")
          .doc("wall clock: sleep until spin_us before each cycle's deadline, then busy-wait; costs spin_us of CPU per "
               "period"),
  };
  return specs;
}

const std::vector<ParamSpec>& fault_params() {
  static const std::vector<ParamSpec> specs{
      ParamSpec::text("type").required()
          .one_of({"hide_marker", "drop_frames", "camera_roll", "nan", "stiffness", "kill_robot_server"})
          .doc("what goes wrong (see docs/realtime-and-safety.md)"),
      ParamSpec::number("at").def(1.0).at_least(0.0).unit("s").doc("loop time at which it happens"),
      ParamSpec::integer("cycles").def(std::int64_t{1}).at_least(-1)
          .doc("hide_marker, drop_frames: for how many control cycles (-1 = to the end of the run)"),
      ParamSpec::integers("points").def(Ints{0}).at_least(0).doc("hide_marker: the tracked points to hide"),
      ParamSpec::number("value").def(0.0).range(-1e6, 1e6)
          .doc("camera_roll: step of the roll in degrees; stiffness: factor on the Young modulus"),
      ParamSpec::numbers("center").optional().size(2).unit("px")
          .doc("camera_roll: the pixel the image turns about (default: the camera's image centre)"),
      ParamSpec::text("signal").def("u").one_of({"x", "s", "eta", "A", "u"})
          .doc("nan: the signal a NaN is written into, once"),
      ParamSpec::integer("robot").def(std::int64_t{0}).at_least(0)
          .doc("kill_robot_server: index into [[robots]] of the robot whose server dies"),
  };
  return specs;
}

namespace {
Doubles optional_doubles(const Params& p, const char* name) { return p.has(name) ? p.get_doubles(name) : Doubles{}; }
}  // namespace

SafetySettings safety_settings(const Params& p) {
  SafetySettings s;
  s.max_velocity = optional_doubles(p, "max_velocity");
  s.max_invalid_time = p.get_double("max_invalid_time");
  s.max_condition = p.get_double("max_condition");
  s.max_acceleration = optional_doubles(p, "max_acceleration");
  s.box_min = optional_doubles(p, "box_min");
  s.box_max = optional_doubles(p, "box_max");
  return s;
}

RealtimeSettings realtime_settings(const Params& p) {
  RealtimeSettings r;
  r.priority = static_cast<int>(p.get_int("priority"));
  r.cpu = static_cast<int>(p.get_int("cpu"));
  r.lock_memory = p.get_bool("lock_memory");
  r.acquisition_thread = p.get_bool("acquisition_thread");
  r.timer_slack_ns = static_cast<long>(p.get_int("timer_slack_ns"));
  r.spin_us = static_cast<long>(p.get_int("spin_us"));
  return r;
}

FaultSpec fault_spec(const Params& p, const SourceLoc& where) {
  FaultSpec f;
  f.type = p.get_string("type");
  f.at = p.get_double("at");
  f.cycles = static_cast<int>(p.get_int("cycles"));
  for (auto i : p.get_ints("points")) f.points.push_back(static_cast<int>(std::min<std::int64_t>(i, 1 << 30)));
  f.value = p.get_double("value");
  f.center = optional_doubles(p, "center");
  f.signal = p.get_string("signal");
  f.robot = static_cast<int>(std::min<std::int64_t>(p.get_int("robot"), 1 << 30));
  f.where = where;
  if (f.type == "stiffness" && !(f.value > 0.0))
    throw LocatedError(where, "[[faults]] stiffness needs value = the factor on the Young modulus (> 0), e.g. 2.0");
  if (f.cycles == 0 && (f.type == "hide_marker" || f.type == "drop_frames"))
    throw LocatedError(where, "[[faults]] " + f.type + " needs cycles >= 1 (or -1 for the rest of the run)");
  return f;
}

const std::vector<ParamSpec>& plugins_params() {
  static const std::vector<ParamSpec> specs{
      ParamSpec::texts("paths").def(Strings{})
          .doc("extra plugin directories, searched after --plugin-path and SOFTSERVO_PLUGIN_PATH"),
  };
  return specs;
}

const std::vector<ParamSpec>& feature_host_params() {
  static const std::vector<ParamSpec> specs{
      ParamSpec::integers("points").required().at_least(0)
          .doc("indices of the tracked points this feature uses, in its order"),
      ParamSpec::numbers("target").required().doc("η* for this block, one value per coordinate"),
  };
  return specs;
}

const std::vector<TopLevelTable>& top_level_tables() {
  static const std::vector<TopLevelTable> tables{
      {"task", false, true},        {"world", false, false},      {"camera", false, false},
      {"tracker", false, true},     {"features", true, true},     {"estimator", false, true},
      {"controller", false, true},  {"robots", true, true},       {"safety", false, false},
      {"plugins", false, false},    {"realtime", false, false},   {"filter", false, false},   {"faults", true, false},
  };
  return tables;
}

}  // namespace softservo::host
