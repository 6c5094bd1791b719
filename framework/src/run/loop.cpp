#include "run/loop.hpp"

#include "realtime/realtime.hpp"
#include "run/acquisition.hpp"
#include "run/point_filter.hpp"
#include "run/csv_log.hpp"
#include "run/fault_injector.hpp"
#include "run/safety.hpp"

#include <fmt/format.h>
#include <softservo/interrupt.hpp>

#include <algorithm>
#include <optional>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

namespace softservo::host {

namespace {

using SteadyClock = std::chrono::steady_clock;

// Per-cycle phase, logged so analyses can tell initialisation from control.
enum Phase { kExplore = 0, kControl = 1, kHold = 2 };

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

std::vector<std::string> log_columns(const Pipeline& p, int k) {
  std::vector<std::string> c{"t", "phase"};
  auto add = [&](const char* prefix, int n) {
    for (int i = 0; i < n; ++i) c.push_back(prefix + std::to_string(i));
  };
  add("x", p.m);
  add("s", 2 * k);
  add("valid", k);
  add("eta", p.m);
  add("err", p.m);
  add("u", p.m);
  add("p", p.m);
  c.push_back("H");
  for (int i = 0; i < p.m; ++i)
    for (int j = 0; j < p.m; ++j) c.push_back("A" + std::to_string(i) + std::to_string(j));
  add("z", p.m);
  add("etadot", p.m);
  add("xdot", p.m);
  c.push_back("cond");
  c.push_back("near_singular");
  c.push_back("limited");
  return c;
}

// Extra columns that components ask for, with their owners.
struct ExtraColumns {
  std::vector<const Component*> owners;
  std::vector<int> counts;
  Vector buffer;
  void collect(const Component* c, const std::string& prefix, std::vector<std::string>& names) {
    if (!c) return;
    auto cols = c->log_columns();
    if (cols.empty()) return;
    owners.push_back(c);
    counts.push_back(static_cast<int>(cols.size()));
    for (auto& n : cols) names.push_back(prefix + "." + n);
  }
  void finish() {
    int total = 0;
    for (int n : counts) total += n;
    buffer = Vector::Zero(std::max(total, 1));
  }
  void write(CsvLog& log) {
    int off = 0;
    for (std::size_t i = 0; i < owners.size(); ++i) {
      owners[i]->log_values(buffer.segment(off, counts[i]));
      log.push(buffer.segment(off, counts[i]));
      off += counts[i];
    }
  }
};

void sleep_until(const timespec& deadline) {
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR) {
  }
}

timespec add_ns(timespec t, long ns) {
  t.tv_nsec += ns;
  while (t.tv_nsec >= 1000000000L) {
    t.tv_nsec -= 1000000000L;
    ++t.tv_sec;
  }
  return t;
}

double seconds(const timespec& t) { return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec); }

}  // namespace

RunResult run_pipeline(Pipeline& p, const PipelineConfig& cfg, const RunOptions& opt) {
  const int m = p.m;
  const double dt = cfg.task.period;
  const bool wall = opt.clock == Clock::Wall;
  RunResult r;
  r.task = cfg.task.name;
  r.clock = wall ? "wall" : "virtual";
  const auto wall_start = SteadyClock::now();

  // ---- set-up: may throw (nothing has been commanded yet) ----
  if (!opt.out_dir.empty()) {
    std::filesystem::create_directories(opt.out_dir);
    std::ofstream(opt.out_dir + "/config.toml") << cfg.resolved_toml;
  }
  if (p.camera) p.camera->start();
  // A driver's start() can wait for long (connecting, retrying); on Ctrl-C it
  // throws Interrupted. Nothing has been commanded: stop the robots that did
  // start and end the run as "interrupted" with its summary.
  for (std::size_t i = 0; i < p.robots.size(); ++i) {
    try {
      p.robots[i].robot->start();
    } catch (const Interrupted&) {
      for (std::size_t j = 0; j < i; ++j)
        if (!p.robots[j].robot->stop()) r.robots_stopped = false;
      r.stop_reason = "interrupted";
      r.final_error = Vector::Zero(m);
      r.wall_time_s = std::chrono::duration<double>(SteadyClock::now() - wall_start).count();
      if (!opt.out_dir.empty()) write_summary(opt.out_dir + "/summary.json", r);
      return r;
    }
  }
  if (p.world) p.world->start();

  Vector x = Vector::Zero(m), eta = Vector::Zero(m), err = Vector::Zero(m);
  Vector deta = Vector::Zero(m), dx = Vector::Zero(m), etadot = Vector::Zero(m), xdot = Vector::Zero(m);
  Vector z = Vector::Zero(m), u_explore = Vector::Zero(m), zero = Vector::Zero(m);
  // The measurement: the x the points were taken at, and the last pair the
  // estimator saw (δη and δx always span the same two instants).
  Vector x_meas = Vector::Zero(m), x_meas_prev(m), eta_prev(m);
  double t_meas = 0.0, t_meas_prev = 0.0;
  Matrix A = Matrix::Zero(m, m);
  ControlOutput out(m);
  Frame frame;
  PointSet s_track, s;  // the tracker's own points; the measurement (after injected faults)
  auto read_robots = [&] {
    for (auto& rb : p.robots) rb.robot->read(x.segment(rb.offset, rb.dof));
  };
  auto grab = [&](double t) { return !p.camera || p.camera->grab(t, frame); };
  const Frame* frame_ptr = nullptr;

  read_robots();
  if (!grab(0.0)) throw Error("the camera gave no first frame");
  if (p.camera) frame_ptr = &frame;
  p.tracker->init(frame_ptr, TrackContext{0.0, x}, s_track);
  const int k = p.tracker->point_count();
  if (s_track.size() != k) s_track.resize(k);
  p.check_points(cfg, k);
  s = s_track;
  x_meas = x;
  std::optional<run::PointFilter> point_filter;
  if (cfg.filter.enabled) {
    point_filter.emplace(dt, cfg.filter.cutoff_hz);
    point_filter->reset(k);
  }

  // Features: true when every used point is valid; fills η.
  auto eval_features = [&]() {
    for (auto& f : p.features) {
      for (std::size_t j = 0; j < f.points.size(); ++j) {
        const int idx = f.points[j];
        if (!s.valid[static_cast<std::size_t>(idx)]) return false;
        f.s_local.segment<2>(2 * static_cast<long>(j)) = s.uv.segment<2>(2 * idx);
      }
      f.feature->eval(f.s_local, eta.segment(f.offset, f.dim), f.jac);
    }
    return true;
  };
  if (!eval_features()) throw Error("a point a feature uses is not valid in the first frame");
  if (!eta.allFinite()) throw Error("a feature returned a non-finite value on the first frame");
  p.estimator->reset(eta, x);
  p.controller->reset(m);
  SafetyLayer safety;
  safety.configure(cfg.safety, m, p.robots, dt);
  FaultInjector faults;
  faults.configure(cfg.faults, p, k);

  CsvLog log;
  std::vector<std::string> columns = log_columns(p, k);
  ExtraColumns extra;
  extra.collect(p.world.get(), "world", columns);
  extra.collect(p.camera.get(), "camera", columns);
  extra.collect(p.tracker.get(), "tracker", columns);
  extra.collect(p.estimator.get(), "estimator", columns);
  extra.collect(p.controller.get(), "controller", columns);
  for (auto& rb : p.robots) extra.collect(rb.robot.get(), rb.table, columns);
  extra.finish();
  if (!opt.out_dir.empty()) log.open(opt.out_dir + "/log.csv", columns);

  // Reserved up front (no allocation in the loop); a huge duration is capped
  // here, not cast from a double out of range.
  const double planned = std::ceil(cfg.task.duration / dt - 1e-9) + 1;
  const long max_cycles = planned < 1e7 ? static_cast<long>(planned) : 10'000'000L;
  std::vector<float> cycle_us, jitter_us;
  cycle_us.reserve(static_cast<std::size_t>(std::min<long>(max_cycles, 10'000'000)));
  if (wall) jitter_us.reserve(cycle_us.capacity());

  // Wall clock: the camera and tracker on their own thread, unless a
  // simulated world is stepped by this loop (it is not thread-safe) or an
  // observer wants the frame each cycle.
  std::unique_ptr<Acquisition> acquisition;
  if (wall && cfg.realtime.acquisition_thread) {
    bool observers_need_frame = false;
    for (auto* o : opt.observers) observers_need_frame = observers_need_frame || o->needs_frame();
    if (p.world || observers_need_frame) {
      if (!opt.quiet)
        std::cerr << "note: camera and tracker run in the control thread ("
                  << (p.world ? "a simulated world is stepped by the loop" : "an observer reads every frame") << ")\n";
    } else {
      acquisition = std::make_unique<Acquisition>(p, s_track, x, frame);
      frame_ptr = nullptr;  // the frame belongs to the acquisition thread now
    }
  }
  rt::Applied realtime;
  if (wall) {
    realtime = rt::apply_to_this_thread(cfg.realtime);
    for (const auto& w : realtime.warnings) std::cerr << w << "\n";
    rt::prefault_stack();
  }

  auto view = [&](double tt, VectorCRef u) {
    return CycleObserver::View{tt, frame_ptr, s, eta, err, p.target, u, p};
  };
  err = eta - p.target;
  for (auto* o : opt.observers) o->on_start(view(0.0, zero));
  if (acquisition) acquisition->start();

  // ---- the loop: nothing below throws or allocates on the normal path ----
  x_meas_prev = x_meas;
  eta_prev = eta;
  double settled = 0.0, invalid_time = 0.0;
  std::optional<double> entered;
  std::string stop, why;
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  const long period_ns = static_cast<long>(std::llround(dt * 1e9));
  long n = 0;
  double t = 0.0;
  bool valid = true;
  auto fault = [&](const std::string& what) { stop = "fault: " + what; };

  for (;; ++n) {
    t = static_cast<double>(n) * dt;
    if (wall) {
      sleep_until(next);
      timespec now{};
      clock_gettime(CLOCK_MONOTONIC, &now);
      const double late = seconds(now) - seconds(next);
      jitter_us.push_back(static_cast<float>(std::abs(late) * 1e6));
      if (late > dt) ++r.deadline_misses;
      next = add_ns(next, period_ns);
    }
    const auto c0 = SteadyClock::now();
    Phase phase = kControl;
    bool limited = false;
    out.u.setZero();

    // ---- measure: x, then the newest points ----
    bool fresh = n == 0;  // a new measurement this cycle (the first is init's)
    if (!faults.begin_cycle(t, why)) fault(why);
    if (stop.empty() && n > 0) {
      read_robots();
      if (acquisition) {
        acquisition->request(t, x);
        if (const Measurement* meas = acquisition->take()) {
          if (!meas->camera_ok) fault("camera stream ended or failed");
          else if (!faults.frame_dropped()) {
            s.uv = meas->s.uv;
            std::copy(meas->s.valid.begin(), meas->s.valid.end(), s.valid.begin());
            x_meas = meas->x;
            t_meas = meas->t;
            fresh = true;
          }
        }
      } else if (!faults.frame_dropped()) {
        if (!grab(t)) {
          fault("camera stream ended or failed");
        } else {
          p.tracker->track(frame_ptr, TrackContext{t, x}, s_track);
          s.uv = s_track.uv;
          std::copy(s_track.valid.begin(), s_track.valid.end(), s.valid.begin());
          x_meas = x;
          t_meas = t;
          fresh = true;
        }
      }
    }
    faults.apply("x", x);
    if (fresh) faults.apply_to_points(s);
    if (fresh && point_filter) point_filter->apply(s);
    Status st;
    if (stop.empty() && !(st = safety.check_finite("x", x))) fault(st.message());
    if (stop.empty() && !(st = safety.check_position(x))) fault(st.message());
    if (stop.empty() && !(st = safety.check_points(s))) fault(st.message());

    // ---- features and the estimator ----
    if (stop.empty()) {
      valid = eval_features();
      if (valid) {
        faults.apply("eta", eta);
        if (!(st = safety.check_finite("eta", eta))) fault(st.message());
      }
    }
    if (stop.empty()) {
      if (valid) {
        err = eta - p.target;
        invalid_time = 0.0;
      } else {
        invalid_time += dt;
      }
      if (valid && fresh && n > 0) {
        deta = eta - eta_prev;
        dx = x_meas - x_meas_prev;
        const double span = std::max(t_meas - t_meas_prev, dt);
        etadot = deta / span;
        xdot = dx / span;
        p.estimator->update(EstimatorInput{t, span, eta, x_meas, deta, dx});
        eta_prev = eta;
        x_meas_prev = x_meas;
        t_meas_prev = t_meas;
      } else if (n > 0) {
        deta.setZero();
        dx.setZero();
      }
      A = p.estimator->jacobian();
      faults.apply_to_jacobian(A);
      z.noalias() = A * xdot;
      if (!(st = safety.check_jacobian(A))) fault(st.message());
    }

    // ---- the law, then the safety layer ----
    if (stop.empty()) {
      if (!valid) {
        phase = kHold;
        if (invalid_time > cfg.safety.max_invalid_time) {
          std::string lost;
          for (int i = 0; i < k; ++i)
            if (!s.valid[static_cast<std::size_t>(i)]) lost += (lost.empty() ? "" : " ") + std::to_string(i);
          fault(fmt::format("points invalid, {:.3f} s > max_invalid_time {:.3f} s (points {})", invalid_time,
                            cfg.safety.max_invalid_time, lost));
        }
      } else if (p.estimator->exploring(u_explore)) {
        phase = kExplore;
        out.u = u_explore;
        r.init_time_s = t + dt;
      } else {
        p.controller->update(ControlInput{t, dt, err, eta, x, A}, out);
      }
    }
    if (stop.empty()) {
      faults.apply("u", out.u);
      if (!(st = safety.limit_command(out.u, x, limited))) fault(st.message());
    }
    if (stop.empty() && phase == kControl) {
      if ((err.array().abs() < p.tolerance.array()).all()) {
        if (!entered) entered = t;
        settled += dt;
        if (settled >= cfg.task.settle - 1e-12) stop = "converged";
      } else {
        settled = 0.0;
        entered.reset();
      }
    }
    if (stop.empty() && t + 1e-12 >= cfg.task.duration) stop = "timeout";
    if (stop.empty() && ((opt.interrupt && opt.interrupt->load()) || stop_requested())) stop = "interrupted";

    // ---- command: only a command that passed every guard reaches a robot ----
    if (stop.empty()) {
      for (auto& rb : p.robots) {
        st = rb.robot->command(out.u.segment(rb.offset, rb.dof), dt);
        if (!st) {
          fault(rb.table + " refused the command: " + st.message());
          break;
        }
      }
    }
    const VectorCRef u_sent = stop.empty() ? VectorCRef(out.u) : VectorCRef(zero);
    safety.sent(u_sent);

    if (log.is_open()) {
      log.push(t);
      log.push(static_cast<double>(phase));
      log.push(x);
      log.push(s.uv);
      for (int i = 0; i < k; ++i) log.push(s.valid[static_cast<std::size_t>(i)] ? 1.0 : 0.0);
      log.push(eta);
      log.push(err);
      log.push(u_sent);
      log.push(out.p);
      log.push(out.energy);
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j) log.push(A(i, j));
      log.push(z);
      log.push(etadot);
      log.push(xdot);
      log.push(safety.last_condition());
      log.push(out.near_singular ? 1.0 : 0.0);
      log.push(limited ? 1.0 : 0.0);
      extra.write(log);
      log.end_row();
    }
    const float compute_us = std::chrono::duration<float, std::micro>(SteadyClock::now() - c0).count();
    cycle_us.push_back(compute_us);
    if (wall && compute_us > static_cast<float>(dt * 1e6)) ++r.overruns;
    for (auto* o : opt.observers) o->on_cycle(view(t, u_sent));
    if (!stop.empty()) break;

    if (p.world) {
      st = p.world->advance(t, dt);
      if (!st) {
        fault("world: " + st.message());
        break;
      }
    }
  }

  // ---- stop: always bring every robot to rest ----
  for (auto& rb : p.robots) {
    const Status st = rb.robot->stop();
    if (!st) {
      r.robots_stopped = false;
      stop += "; " + rb.table + " stop() not confirmed: " + st.message();
    }
  }
  if (acquisition) acquisition->stop();
  rt::release(realtime);
  log.close();
  for (auto* o : opt.observers) o->on_finish(view(t, zero));
  r.stop_reason = stop;
  r.converged = stop == "converged";
  r.converge_time_s = r.converged ? entered : std::nullopt;
  r.time_s = t;
  r.cycles = n + 1;
  r.final_error = err;
  r.final_error_norm = err.norm();
  r.wall_time_s = std::chrono::duration<double>(SteadyClock::now() - wall_start).count();
  r.cycle_time_us = stats_of(cycle_us);
  r.jitter_us = stats_of(jitter_us);
  r.faults_injected = faults.fired();
  if (!opt.out_dir.empty()) write_summary(opt.out_dir + "/summary.json", r);
  return r;
}

}  // namespace softservo::host
