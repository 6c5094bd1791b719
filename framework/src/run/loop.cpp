#include "run/loop.hpp"

#include "config/source_location.hpp"
#include "observe/component_observer.hpp"
#include "realtime/realtime.hpp"
#include "run/control_cycle.hpp"
#include "run/csv_log.hpp"
#include "run/cycle_pacer.hpp"
#include "run/log_schema.hpp"
#include "run/measurement_source.hpp"
#include "softservo/error.hpp"
#include "util/checked_file.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

namespace softservo::host {

namespace {

using SteadyClock = std::chrono::steady_clock;

TimingStats stats_of(std::vector<float>& samples) {
  TimingStats s;
  if (samples.empty()) return s;
  auto at = [&](double q) {
    const std::size_t k = std::min(samples.size() - 1, static_cast<std::size_t>(q * (samples.size() - 1) + 0.5));
    std::nth_element(samples.begin(), samples.begin() + static_cast<long>(k), samples.end());
    return static_cast<double>(samples[k]);
  };
  s.median = at(0.5);
  s.p99 = at(0.99);
  s.max = *std::max_element(samples.begin(), samples.end());
  return s;
}

// Cycles reserved up front (no allocation in the loop); a huge duration is
// capped here, not cast from a double out of range.
long planned_cycles(const PipelineConfig& cfg) {
  const double planned = std::ceil(cfg.task.duration / cfg.task.period - 1e-9) + 1;
  return planned < 1e7 ? static_cast<long>(planned) : 10'000'000L;
}

// Set-up: the devices started and the first measurement taken (x, the first
// frame, the tracker's initial points). May throw: nothing has been
// commanded yet.
struct FirstMeasurement {
  Vector x;
  Frame frame;
  PointSet tracked;  // the tracker's own points
};

FirstMeasurement start_and_measure(Pipeline& p, const PipelineConfig& cfg) {
  if (p.camera) p.camera->start();
  // A driver's start() can wait for long (connecting, retrying); on Ctrl-C
  // it throws Interrupted. Nothing has been commanded: the robots that did
  // start are stopped before the run ends as "interrupted".
  for (std::size_t i = 0; i < p.robots.size(); ++i) {
    try {
      p.robots[i].robot->start();
    } catch (const Interrupted&) {
      for (std::size_t j = 0; j < i; ++j) p.robots[j].robot->stop();
      throw;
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

// Wall clock: the camera and tracker on their own thread, unless a
// simulated world is stepped by this loop (it is not thread-safe) or an
// observer wants the frame each cycle.
std::unique_ptr<MeasurementSource> choose_source(Pipeline& p, const PipelineConfig& cfg, const RunOptions& opt,
                                                 const std::vector<CycleObserver*>& observers,
                                                 FirstMeasurement& first) {
  if (opt.clock == Clock::Wall && cfg.realtime.acquisition_thread) {
    bool observers_need_frame = false;
    for (auto* o : observers) observers_need_frame = observers_need_frame || o->needs_frame();
    if (!p.world && !observers_need_frame) return make_threaded_source(p, first.frame, first.tracked, first.x);
    if (!opt.quiet)
      std::cerr << "note: camera and tracker run in the control thread ("
                << (p.world ? "a simulated world is stepped by the loop" : "an observer reads every frame") << ")\n";
  }
  return make_in_thread_source(p, first.frame, first.tracked);
}

// The end of every run: every robot brought to rest, the threads joined,
// the log closed and the result filled in.
void finish(Pipeline& p, const CycleSignals& sig, const ControlCycle& cycle, RunResult& r) {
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
  r.converge_time_s = r.converged ? cycle.converge_time() : std::nullopt;
  r.time_s = sig.t;
  r.cycles = sig.n + 1;
  r.final_error = sig.err;
  r.final_error_norm = sig.err.norm();
  // A run that stops while exploring explored until the stop, not a period beyond it.
  r.init_time_s = std::min(cycle.init_time(), r.time_s);
  const ConvergenceJudge& judge = cycle.judge();
  if (judge.noise_known()) r.noise = judge.noise();
  r.noise_window_s = judge.window_s();
  r.faults_injected = cycle.faults().fired();
}

// summary.json after the run: a failure is recorded, not thrown (the robots
// are already at rest; the caller reports it).
void write_summary_into(const std::string& dir, RunResult& r) {
  try {
    write_summary(dir + "/summary.json", r);
  } catch (const OutputError& e) {
    if (r.output_error.empty()) r.output_error = e.what();
  }
}

// What a result says of the run before it starts: its task, dimensions, clock and units.
RunResult result_of(const Pipeline& p, const PipelineConfig& cfg, bool wall) {
  RunResult r;
  r.task = cfg.task.name;
  r.m = p.m;
  r.n = p.n;
  r.clock = wall ? "wall" : "virtual";
  r.units = run_units(cfg, p);
  return r;
}

}  // namespace

RunResult run_pipeline(Pipeline& p, const PipelineConfig& cfg, const RunOptions& opt) {
  const bool wall = opt.clock == Clock::Wall;
  RunResult r = result_of(p, cfg, wall);
  const auto wall_start = SteadyClock::now();

  // ---- set-up: may throw (nothing has been commanded yet) ----
  if (!opt.out_dir.empty()) {
    std::filesystem::create_directories(opt.out_dir);
    write_whole_file(opt.out_dir + "/config.toml", cfg.resolved_toml);  // OutputError: nothing has started
  }
  FirstMeasurement first;
  try {
    first = start_and_measure(p, cfg);
  } catch (const Interrupted&) {  // Ctrl-C while a robot was connecting
    r.stop.kind = StopKind::Interrupted;
    r.final_error = Vector::Zero(p.m);
    r.wall_time_s = std::chrono::duration<double>(SteadyClock::now() - wall_start).count();
    if (!opt.out_dir.empty()) write_summary_into(opt.out_dir, r);
    return r;
  }
  // The host's own observers (--video, ...), then the pipeline's [[observers]].
  std::vector<CycleObserver*> observers = opt.observers;
  std::vector<std::unique_ptr<ComponentObserver>> components;
  for (const auto& slot : p.observers) {
    components.push_back(std::make_unique<ComponentObserver>(slot, cfg));
    observers.push_back(components.back().get());
  }
  CycleSignals sig(p.m, p.n, first.tracked.size());
  sig.x = first.x;
  sig.x_meas = first.x;
  sig.s = first.tracked;
  std::unique_ptr<MeasurementSource> source = choose_source(p, cfg, opt, observers, first);
  ControlCycle cycle(p, cfg, sig, *source, opt.interrupt);
  cycle.prepare();

  CsvLog log;
  const LogSchema schema(p, sig.s.size());
  if (!opt.out_dir.empty()) {
    try {
      log.open(opt.out_dir + "/log.csv", schema.header());
    } catch (const OutputError&) {  // the robots have started: at rest before the error is reported
      for (auto& rb : p.robots) rb.robot->stop();
      throw;
    }
  }
  const long max_cycles = planned_cycles(cfg);
  std::vector<float> cycle_us;
  cycle_us.reserve(static_cast<std::size_t>(max_cycles));
  rt::Applied realtime;
  if (wall) {
    realtime = rt::apply_to_this_thread(cfg.realtime);
    for (const auto& w : realtime.warnings) std::cerr << w << "\n";
    rt::prefault_stack();
    r.realtime = RealtimeApplied{realtime.fifo ? cfg.realtime.priority : 0,
                                 realtime.pinned ? cfg.realtime.cpu : -1,
                                 realtime.locked,
                                 realtime.timer_slack_ns,
                                 cfg.realtime.spin_us,
                                 source->own_thread()};
  }
  const Vector zero = Vector::Zero(p.n);
  std::string stop_reason;  // filled at the stop, for on_finish
  // The frame (its pixels finished: source->frame()) only when an observer reads it.
  const bool frame_read = std::any_of(observers.begin(), observers.end(), [](auto* o) { return o->needs_frame(); });
  auto view = [&](VectorCRef u, long n) {
    return CycleObserver::View{sig.t,
                               frame_read ? source->frame() : nullptr,
                               sig.s,
                               sig.eta,
                               sig.err,
                               p.target,
                               u,
                               p,
                               sig,
                               n,
                               stop_reason.c_str()};
  };
  for (auto* o : observers) o->on_start(view(zero, -1));
  source->start();

  // ---- the loop: nothing below throws or allocates on the normal path ----
  CyclePacer pacer(wall, cfg.task.period, max_cycles, wall ? cfg.realtime.spin_us * 1000L : 0);
  for (long n = 0;; ++n) {
    pacer.wait();
    const auto c0 = SteadyClock::now();
    cycle.run_stages(n);
    if (log.is_open()) {
      schema.write_row(sig, log);
      // A log that can no longer be written (disk full) stops the run: its
      // outputs would not be what it did.
      if (!log.ok() && !sig.stop.stopped()) sig.stop = Stop::fault(FaultCause::Output, log.write_error());
    }
    const float compute_us = std::chrono::duration<float, std::micro>(SteadyClock::now() - c0).count();
    cycle_us.push_back(compute_us);
    if (wall && compute_us > static_cast<float>(cfg.task.period * 1e6)) ++r.overruns;
    for (auto* o : observers) o->on_cycle(view(sig.u_sent, n));
    if (sig.stop.stopped()) break;
    cycle.advance();
    if (sig.stop.stopped()) break;
  }

  // ---- stop: always bring every robot to rest ----
  finish(p, sig, cycle, r);
  source->stop();
  rt::release(realtime);
  log.close();
  if (!log.ok()) r.output_error = log.write_error();
  stop_reason = r.stop.text();
  for (auto* o : observers) o->on_finish(view(zero, static_cast<long>(sig.n)));
  r.wall_time_s = std::chrono::duration<double>(SteadyClock::now() - wall_start).count();
  r.cycle_time_us = stats_of(cycle_us);
  r.jitter_us = stats_of(pacer.jitter_us());
  r.deadline_misses = pacer.deadline_misses();
  if (!opt.out_dir.empty()) write_summary_into(opt.out_dir, r);
  if (const std::string w = noise_warning(r, p.tolerance); !w.empty() && !opt.quiet) std::cerr << w << "\n";
  return r;
}

}  // namespace softservo::host
