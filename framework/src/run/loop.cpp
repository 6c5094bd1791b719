#include "run/loop.hpp"

#include "config/source_location.hpp"
#include "observe/observer_set.hpp"
#include "realtime/realtime.hpp"
#include "run/control_cycle.hpp"
#include "run/csv_log.hpp"
#include "run/cycle_pacer.hpp"
#include "run/cycle_timer.hpp"
#include "run/log_schema.hpp"
#include "run/measurement_source.hpp"
#include "softservo/error.hpp"
#include "softservo/log_router.hpp"
#include "util/checked_file.hpp"
#include "util/messages.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>

namespace softservo::host {

namespace {

using SteadyClock = std::chrono::steady_clock;

// Cycles reserved up front (no allocation in the loop); a huge duration is
// capped here, not cast from a double out of range.
long planned_cycles(const PipelineConfig& cfg) {
  const double planned = std::ceil(cfg.task.duration / cfg.task.period - 1e-9) + 1;
  return planned < 1e7 ? static_cast<long>(planned) : 10'000'000L;
}

// What summary.json holds before anything ran.
RunResult empty_result(const Pipeline& p, const PipelineConfig& cfg, const RunOptions& opt) {
  RunResult r;
  r.task = cfg.task.name;
  r.m = p.m;
  r.n = p.n;
  r.clock = to_string(opt.clock);
  r.units = run_units(cfg, p);
  r.final_error = Vector::Zero(p.m);
  return r;
}

// Set-up: the devices started and the first measurement taken (x, the first
// frame, the tracker's initial points). May throw: nothing has been
// commanded yet.
struct FirstMeasurement {
  Vector x;
  Frame frame;
  PointSet tracked;  // the tracker's own points
};

// Nothing when Ctrl-C came while a driver's start() was waiting (connecting,
// retrying): the robots that did start are at rest again, and the run ends
// as "interrupted".
std::optional<FirstMeasurement> start_and_measure(Pipeline& p, const PipelineConfig& cfg) {
  if (p.camera) p.camera->start();
  for (std::size_t i = 0; i < p.robots.size(); ++i) {
    try {
      p.robots[i].robot->start();
    } catch (const Interrupted&) {
      for (std::size_t j = 0; j < i; ++j) p.robots[j].robot->stop();
      return std::nullopt;
    }
  }
  if (p.world) p.world->start();
  FirstMeasurement first;
  first.x = Vector::Zero(p.n);
  for (auto& rb : p.robots) rb.robot->read(first.x.segment(rb.offset, rb.dof));
  if (p.camera && !p.camera->grab(0.0, first.frame))
    throw LocatedError(cfg.camera ? cfg.camera->where : SourceLoc{cfg.path, 1, 1},
                       "[camera] (" + (cfg.camera ? cfg.camera->plugin : std::string("?")) + ") gave no first frame");
  p.tracker->init(p.camera ? &first.frame : nullptr, TrackContext{0.0, first.x}, first.tracked);
  const int k = p.tracker->point_count();
  if (first.tracked.size() != k) first.tracked.resize(k);
  p.check_points(cfg, k);
  return first;
}

CycleSignals first_signals(const Pipeline& p, const FirstMeasurement& first) {
  CycleSignals sig(p.m, p.n, first.tracked.size());
  sig.x = first.x;
  sig.x_meas = first.x;
  sig.s = first.tracked;
  return sig;
}

// Wall clock: the camera and tracker on their own thread, unless a
// simulated world is stepped by this loop (it is not thread-safe) or an
// observer reads the frame each cycle.
std::unique_ptr<MeasurementSource> choose_source(Pipeline& p, const PipelineConfig& cfg, const RunOptions& opt,
                                                 bool observers_read_frame, FirstMeasurement& first) {
  if (opt.clock == Clock::Wall && cfg.realtime.acquisition_thread) {
    if (!p.world && !observers_read_frame) return make_threaded_source(p, first.frame, first.tracked, first.x);
    if (!opt.quiet)
      print_note(std::string("camera and tracker run in the control thread (") +
                 (p.world ? "a simulated world is stepped by the loop" : "an observer reads every frame") + ")");
  }
  return make_in_thread_source(p, first.frame, first.tracked);
}

// Everything the cycles run with, made once the robots have started (the
// first measurement outlives it: the in-thread source keeps its frame).
struct Loop {
  Loop(Pipeline& p, const PipelineConfig& cfg, const RunOptions& opt, FirstMeasurement& first)
      : observers(p, cfg),
        sig(first_signals(p, first)),
        source(choose_source(p, cfg, opt, observers.reads_frame(), first)),
        schema(p, sig.s.size()),
        cycle(p, cfg, sig, *source, CycleRecord{log, schema, observers}, opt.interrupt) {
    cycle.prepare();
    if (!opt.out_dir.empty()) log.open(opt.out_dir + "/log.csv", schema.header());
  }
  // The frame the observers are shown (its pixels finished), when one reads it.
  const Frame* observed_frame() const { return observers.reads_frame() ? source->frame() : nullptr; }

  ObserverSet observers;
  CycleSignals sig;
  std::unique_ptr<MeasurementSource> source;
  const LogSchema schema;
  CsvLog log;
  ControlCycle cycle;
};

// A set-up failure after the robots started (points the tracker did not
// find, a log that cannot be opened) brings them to rest before it is
// reported.
std::unique_ptr<Loop> set_up_loop(Pipeline& p, const PipelineConfig& cfg, const RunOptions& opt,
                                  FirstMeasurement& first) {
  try {
    return std::make_unique<Loop>(p, cfg, opt, first);
  } catch (...) {
    for (auto& rb : p.robots) rb.robot->stop();
    throw;
  }
}

// Wall clock: the [realtime] requests applied to this, the control, thread
// (and what was granted recorded for summary.json).
rt::Applied apply_realtime(const PipelineConfig& cfg, const RunOptions& opt, const MeasurementSource& source,
                           RunResult& r) {
  if (opt.clock != Clock::Wall) return {};
  rt::Applied realtime = rt::apply_to_this_thread(cfg.realtime);
  for (const auto& w : realtime.warnings) print_line(w);
  rt::prefault_stack();
  r.realtime = RealtimeApplied{realtime.fifo ? cfg.realtime.priority : 0,
                               realtime.pinned ? cfg.realtime.cpu : -1,
                               realtime.locked,
                               realtime.timer_slack_ns,
                               cfg.realtime.spin_us,
                               source.own_thread()};
  return realtime;
}

// The cycles, one per period (wall clock: to absolute deadlines), each
// timed whole, until one stops the run. Nothing here throws or allocates on
// the normal path.
class Pacing {
 public:
  Pacing(const PipelineConfig& cfg, const RunOptions& opt)
      : pacer_(opt.clock == Clock::Wall, cfg.task.period, planned_cycles(cfg),
               opt.clock == Clock::Wall ? cfg.realtime.spin_us * 1000L : 0),
        timer_(opt.clock == Clock::Wall, cfg.task.period, planned_cycles(cfg)) {}

  void run(ControlCycle& cycle, const CycleSignals& sig) {
    for (long n = 0; !sig.stop.stopped(); ++n) {
      pacer_.wait();
      timer_.start();
      cycle.run(n);
      timer_.stop();
      logging::drain();  // what the components logged this cycle (log_router.hpp), after its timing
    }
  }
  // After the robots are at rest: the statistics take a while on a long run.
  void report(RunResult& r) {
    r.cycle_time_us = timing_stats(timer_.samples_us());
    r.jitter_us = timing_stats(pacer_.jitter_us());
    r.deadline_misses = pacer_.deadline_misses();
    r.overruns = timer_.overruns();
  }

 private:
  CyclePacer pacer_;
  CycleTimer timer_;
};

// The end of every run that started: every robot brought to rest, then the
// result filled in.
void stop_robots(Pipeline& p, const Loop& loop, RunResult& r) {
  const CycleSignals& sig = loop.sig;
  Stop stop = sig.stop;
  for (auto& rb : p.robots) {
    const Status st = rb.robot->stop();
    if (!st) {
      r.robots_stopped = false;
      stop.note += (stop.note.empty() ? "" : "; ") + rb.table + " stop() not confirmed: " + st.message();
    }
  }
  r.stop = stop;
  r.converged = stop.is(StopKind::Converged);
  r.converge_time_s = r.converged ? loop.cycle.converge_time() : std::nullopt;
  r.time_s = sig.t;
  r.cycles = sig.n + 1;
  r.final_error = sig.err;
  r.final_error_norm = sig.err.norm();
  // A run that stops while exploring explored until the stop, not a period beyond it.
  r.init_time_s = std::min(loop.cycle.init_time(), r.time_s);
  const ConvergenceJudge& judge = loop.cycle.judge();
  if (judge.noise_known()) r.noise = judge.noise();
  r.noise_window_s = judge.window_s();
  r.faults_injected = loop.cycle.faults().fired();
  const ProgressMonitor& progress = loop.cycle.progress();
  for (const auto& e : progress.events()) r.progress_actions.push_back({e.t, to_string(e.action)});
  r.progress_gain_scale = progress.gain_scale();
}

// The threads joined and log.csv closed (every row written, or the reason
// it could not be).
void close_outputs(Loop& loop, const rt::Applied& realtime, RunResult& r) {
  loop.source->stop();
  rt::release(realtime);
  loop.log.close();
  if (!loop.log.ok()) r.output_error = loop.log.write_error();
}

// The wall time and summary.json: a failure is recorded, not thrown (the
// robots are already at rest; the caller reports it).
RunResult completed(RunResult r, const RunOptions& opt, SteadyClock::time_point wall_start) {
  r.wall_time_s = std::chrono::duration<double>(SteadyClock::now() - wall_start).count();
  if (opt.out_dir.empty()) return r;
  try {
    write_summary(opt.out_dir + "/summary.json", r);
  } catch (const OutputError& e) {
    if (r.output_error.empty()) r.output_error = e.what();
  }
  return r;
}

}  // namespace

RunResult run_pipeline(Pipeline& p, const PipelineConfig& cfg, const RunOptions& opt) {
  const auto wall_start = SteadyClock::now();
  RunResult r = empty_result(p, cfg, opt);
  if (!opt.out_dir.empty()) {
    std::filesystem::create_directories(opt.out_dir);
    write_whole_file(opt.out_dir + "/config.toml", cfg.resolved_toml);  // OutputError: nothing has started
  }
  std::optional<FirstMeasurement> first = start_and_measure(p, cfg);
  if (!first) {
    r.stop.kind = StopKind::Interrupted;
    return completed(std::move(r), opt, wall_start);
  }
  const std::unique_ptr<Loop> loop = set_up_loop(p, cfg, opt, *first);
  const rt::Applied realtime = apply_realtime(cfg, opt, *loop->source, r);
  loop->observers.start(loop->sig, loop->observed_frame());
  loop->source->start();
  Pacing pacing(cfg, opt);
  pacing.run(loop->cycle, loop->sig);

  stop_robots(p, *loop, r);  // always, first: every robot at rest
  close_outputs(*loop, realtime, r);
  loop->observers.finish(loop->sig, loop->observed_frame(), r.stop.text());
  pacing.report(r);
  r = completed(std::move(r), opt, wall_start);
  if (const std::string w = noise_warning(r, p.tolerance); !w.empty() && !opt.quiet) print_line(w);
  return r;
}

}  // namespace softservo::host
