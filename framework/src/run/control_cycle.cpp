#include "run/control_cycle.hpp"

#include "config/source_location.hpp"

#include "softservo/angles.hpp"
#include "softservo/error.hpp"
#include "softservo/interrupt.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace softservo::host {

ControlCycle::ControlCycle(Pipeline& p, const PipelineConfig& cfg, CycleSignals& sig, MeasurementSource& source,
                           CycleRecord record, const std::atomic<bool>* interrupt)
    : p_(p),
      cfg_(cfg),
      sig_(sig),
      source_(source),
      record_(record),
      interrupt_(interrupt),
      dt_(cfg.task.period),
      judge_(p.tolerance, cfg.task.settle, cfg.task.period),
      u_explore_(Vector::Zero(p.n)),
      zero_(Vector::Zero(p.n)) {
  const int k = sig.s.size();
  safety_.configure(cfg.safety, p.m, p.n, p.robots, dt_);
  faults_.configure(cfg.faults, p, k);
  if (cfg.filter.enabled) {
    point_filter_.emplace(dt_, cfg.filter.cutoff_hz);
    point_filter_->reset(k);
  }
  relearnable_ = dynamic_cast<Relearnable*>(p.estimator.get());
  progress_.configure(cfg.progress, p.tolerance, p.periods, dt_, relearnable_ != nullptr);
  dither_.configure(cfg.progress, p.tolerance, p.periods, dt_, p.n);
}

void ControlCycle::prepare() {
  // Each error names the feature's table in the pipeline file (file:line:col).
  const auto where = [&](std::size_t i, const char* key) {
    return i < cfg_.features.size() ? cfg_.features[i].locate(key) : cfg_.tracker.where;
  };
  const FeaturesOut first = eval_features();
  if (first == FeaturesOut::InvalidPoint) {
    for (std::size_t i = 0; i < p_.features.size(); ++i)
      for (const int idx : p_.features[i].points)
        if (!sig_.s.valid[static_cast<std::size_t>(idx)])
          throw LocatedError(where(i, "points"), "[" + p_.features[i].table + "] (" + p_.features[i].feature_name +
                                                     ") uses point " + std::to_string(idx) +
                                                     ", which the tracker has not found in the first frame");
  }
  if (first == FeaturesOut::Degenerate) {
    const auto i = static_cast<std::size_t>(sig_.degenerate);
    throw LocatedError(where(i, "points"), "[" + p_.features[i].table + "] (" + p_.features[i].feature_name +
                                               ") flags the first frame's points degenerate (coincident or "
                                               "collinear): η cannot be trusted there");
  }
  for (std::size_t i = 0; i < p_.features.size(); ++i)
    if (!sig_.eta.segment(p_.features[i].offset, p_.features[i].dim).allFinite())
      throw LocatedError(where(i, "points"), "[" + p_.features[i].table + "] (" + p_.features[i].feature_name +
                                                 ") returned a non-finite value on the first frame");
  p_.estimator->reset(sig_.eta, sig_.x);
  p_.controller->reset(p_.m);
  wrapped_difference(sig_.eta, p_.target, p_.periods, sig_.err);  // an angle's error the short way round
  eta_prev_ = sig_.eta;
  x_meas_prev_ = sig_.x_meas;
}

void ControlCycle::fault(FaultCause cause, std::string message) {
  if (running()) sig_.stop = Stop::fault(cause, std::move(message));
}

void ControlCycle::run(long n) {
  begin(n);
  measure();
  features();
  estimate();
  control();
  guard();
  judge();
  command();
  record();
  advance();
}

// Clock and fault schedule: what goes wrong on purpose this cycle is armed.
void ControlCycle::begin(long n) {
  sig_.n = n;
  sig_.t = static_cast<double>(n) * dt_;
  sig_.phase = Phase::Control;
  sig_.limited = false;
  sig_.progress = 0;
  sig_.dither = 0.0;
  sig_.out.u.setZero();
  sig_.fresh = n == 0;  // the first measurement is the set-up's
  std::string why;
  if (!faults_.begin_cycle(sig_.t, why)) fault(FaultCause::Injection, why);
}

// x from the robots, then the newest points; both checked before anything
// uses them.
void ControlCycle::measure() {
  if (!running()) return;
  if (sig_.n > 0) {
    for (auto& rb : p_.robots) rb.robot->read(sig_.x.segment(rb.offset, rb.dof));
    const Measured got =
        source_.measure(sig_.t, sig_.x, faults_.frame_dropped(), MeasurementView{sig_.s, sig_.x_meas, sig_.t_meas});
    if (got == Measured::Failed) return fault(FaultCause::Camera, "camera stream ended or failed");
    if (got == Measured::Refused) return fault(FaultCause::Input, source_.refusal());
    sig_.fresh = got == Measured::New;
  }
  faults_.at(Probe::Measured, sig_);
  if (sig_.fresh && point_filter_) point_filter_->apply(sig_.s);
  Status st;
  if (!(st = safety_.check_finite("x", sig_.x))) return fault(FaultCause::NonFinite, st.message());
  if (!(st = safety_.check_position(sig_.x))) return fault(FaultCause::Box, st.message());
  if (!(st = safety_.check_points(sig_.s))) return fault(FaultCause::NonFinite, st.message());
}

// η and the stacked ∂η/∂s from the points each feature uses; stops at the
// first invalid point, and flags the first feature that finds its input
// degenerate (its η is a finite fallback that must not drive the robots).
ControlCycle::FeaturesOut ControlCycle::eval_features() {
  sig_.degenerate = -1;
  sig_.feature_jacobian.setZero();
  for (std::size_t i = 0; i < p_.features.size(); ++i) {
    auto& f = p_.features[i];
    for (std::size_t j = 0; j < f.points.size(); ++j) {
      const int idx = f.points[j];
      if (!sig_.s.valid[static_cast<std::size_t>(idx)]) return FeaturesOut::InvalidPoint;
      f.s_local.segment<2>(2 * static_cast<long>(j)) = sig_.s.uv.segment<2>(2 * idx);
    }
    const FeatureStatus st = f.feature->eval(f.s_local, sig_.eta.segment(f.offset, f.dim), f.jac);
    if (st == FeatureStatus::Degenerate && sig_.degenerate < 0) sig_.degenerate = static_cast<int>(i);
    for (std::size_t j = 0; j < f.points.size(); ++j)
      sig_.feature_jacobian.block(f.offset, 2 * f.points[j], f.dim, 2) += f.jac.middleCols(2 * static_cast<long>(j), 2);
  }
  return sig_.degenerate < 0 ? FeaturesOut::Ok : FeaturesOut::Degenerate;
}

void ControlCycle::features() {
  if (!running()) return;
  const FeaturesOut got = eval_features();
  sig_.valid = got == FeaturesOut::Ok;
  if (!sig_.valid) {
    sig_.invalid_time += dt_;
    return;
  }
  faults_.at(Probe::Featured, sig_);
  if (Status st = safety_.check_finite("eta", sig_.eta); !st) return fault(FaultCause::NonFinite, st.message());
  wrapped_difference(sig_.eta, p_.target, p_.periods, sig_.err);  // an angle's error the short way round
  sig_.invalid_time = 0.0;
}

// δη and δx between the last two fresh, valid measurements update Â.
void ControlCycle::estimate() {
  if (!running()) return;
  if (sig_.valid && sig_.fresh && sig_.n > 0) {
    wrapped_difference(sig_.eta, eta_prev_, p_.periods, sig_.deta);  // a step across an angle's seam is small
    sig_.dx = sig_.x_meas - x_meas_prev_;
    const double span = std::max(sig_.t_meas - t_meas_prev_, dt_);
    sig_.etadot = sig_.deta / span;
    sig_.xdot = sig_.dx / span;
    p_.estimator->update(
        EstimatorInput{sig_.t, span, sig_.eta, sig_.x_meas, sig_.deta, sig_.dx, sig_.feature_jacobian, sig_.s.uv});
    dither_.observe(sig_.eta);
    eta_prev_ = sig_.eta;
    x_meas_prev_ = sig_.x_meas;
    t_meas_prev_ = sig_.t_meas;
  } else if (sig_.n > 0) {
    sig_.deta.setZero();
    sig_.dx.setZero();
  }
  sig_.A = p_.estimator->jacobian();
  faults_.at(Probe::Estimated, sig_);
  sig_.z.noalias() = sig_.A * sig_.xdot;
  Status st = safety_.check_jacobian(sig_.A);
  sig_.condition = safety_.last_condition();
  if (!st && !sig_.A.allFinite()) return fault(FaultCause::NonFinite, st.message());
  // cond(Â) is judged by the control stage, which knows whether Â is
  // complete: during the initialisation phase's test motions it is half
  // built (one column per finished axis) and drives nothing.
  conditioning_ = std::move(st);
}

// u: hold while points are invalid, the estimator's exploration while it
// initialises, else the control law.
void ControlCycle::control() {
  if (!running()) return;
  if (!sig_.valid) {
    sig_.phase = Phase::Hold;
    dither_.pause();
    if (!conditioning_ && !exploring_) return fault(FaultCause::Jacobian, conditioning_.message());
    if (sig_.invalid_time > cfg_.safety.max_invalid_time && sig_.degenerate >= 0) {
      const auto& f = p_.features[static_cast<std::size_t>(sig_.degenerate)];
      fault(FaultCause::Degenerate,
            fmt::format("features degenerate, {} ({}) for {:.3f} s > max_invalid_time {:.3f} s", f.table,
                        f.feature_name, sig_.invalid_time, cfg_.safety.max_invalid_time));
    } else if (sig_.invalid_time > cfg_.safety.max_invalid_time) {
      std::string lost;
      for (int i = 0; i < sig_.s.size(); ++i)
        if (!sig_.s.valid[static_cast<std::size_t>(i)]) lost += (lost.empty() ? "" : " ") + std::to_string(i);
      fault(FaultCause::PointsInvalid, fmt::format("points invalid, {:.3f} s > max_invalid_time {:.3f} s (points {})",
                                                   sig_.invalid_time, cfg_.safety.max_invalid_time, lost));
    }
  } else if (p_.estimator->exploring(u_explore_)) {
    sig_.phase = Phase::Explore;
    exploring_ = true;
    // Each initialisation phase, the first or a relearning, has max_explore_time.
    if (sig_.t - explore_start_ >= cfg_.task.max_explore_time)
      return fault(FaultCause::Exploration, fmt::format("the estimator still explores after max_explore_time {:.3f} s",
                                                        cfg_.task.max_explore_time));
    sig_.out.u = u_explore_;
    explore_speed_ = std::max(explore_speed_, u_explore_.norm());
    dither_.explored(u_explore_);
    dither_.pause();
    if (!controlled_) init_time_ = sig_.t + dt_;
    progress_.pause();
  } else {
    exploring_ = false;
    if (!conditioning_) return fault(FaultCause::Jacobian, conditioning_.message());
    control_law();
  }
}

void ControlCycle::control_law() {
  controlled_ = true;
  p_.controller->update(ControlInput{sig_.t, dt_, sig_.err, sig_.eta, sig_.x, sig_.A, sig_.feature_jacobian}, sig_.out);
  watch_progress();
  if (!running()) return;
  if (progress_.gain_scale() != 1.0) sig_.out.u *= progress_.gain_scale();
  // Where the law's motion leaves a direction unexcited under noise (run/dither.hpp).
  dither_.apply(sig_.t, sig_.err, sig_.out.u);
  sig_.dither = dither_.last();
  // A near-singular Â may ask for any speed: no faster than the motions it was learned from, times the factor.
  // Judged from the host's cond(Â), not the law's near_singular flag: that flag says where the law damped its
  // inverse (its max_condition, 1e4), and a third party's law may not set it (docs/architecture.md §7).
  const double bound = cfg_.safety.explore_speed_factor * explore_speed_;
  if (bound > 0.0 && sig_.condition >= cfg_.safety.explore_speed_condition) {
    const double speed = sig_.out.u.norm();
    if (speed > bound) {
      sig_.out.u *= bound / speed;
      sig_.limited = true;
    }
  }
}

// The progress monitor (run/progress_monitor.hpp) judges the cycle; its
// action takes effect from this cycle on: the estimator relearns (its test
// motions start on the next cycle: this one holds), the gain is lowered, or
// the run stops with the robots held.
void ControlCycle::watch_progress() {
  const ProgressAction a =
      progress_.observe(sig_.t, sig_.A, sig_.dx, sig_.deta, sig_.eta, sig_.err, sig_.fresh && sig_.valid);
  sig_.progress = static_cast<int>(a);
  if (a == ProgressAction::Fault) return fault(FaultCause::Progress, progress_.fault_message());
  if (a == ProgressAction::Relearn || a == ProgressAction::RelearnLowerGain) {
    if (relearnable_ && relearnable_->relearn(sig_.eta, sig_.x)) {
      explore_start_ = sig_.t + dt_;
      sig_.out.u.setZero();
    } else {
      progress_.relearn_refused();
      sig_.progress = static_cast<int>(ProgressAction::LowerGain);
    }
  }
}

// The safety layer: limits u, or stops the run.
void ControlCycle::guard() {
  if (!running()) return;
  faults_.at(Probe::Controlled, sig_);
  Status st;
  if (!(st = safety_.check_finite("u", sig_.out.u))) return fault(FaultCause::NonFinite, st.message());
  if (!(st = safety_.limit_command(sig_.out.u, sig_.x, sig_.limited))) fault(FaultCause::Box, st.message());
}

// Converged (run/convergence_judge.hpp: the settle window's mean inside the
// tolerance, no sample beyond what the noise explains), out of time, or
// interrupted.
void ControlCycle::judge() {
  if (!running()) return;
  if (sig_.phase != Phase::Control) {
    judge_.restart();
  } else if (judge_.add(sig_.t, sig_.err, sig_.fresh && sig_.valid)) {
    entered_ = judge_.window_start();
    sig_.stop.kind = StopKind::Converged;
  }
  if (running() && sig_.t + 1e-12 >= cfg_.task.duration) sig_.stop.kind = StopKind::Timeout;
  // The host's flag, or the SDK's stop request (the same signal handler sets both).
  if (running() && ((interrupt_ && interrupt_->load()) || stop_requested())) sig_.stop.kind = StopKind::Interrupted;
}

// Only a command that passed every guard reaches a robot.
void ControlCycle::command() {
  if (running()) {
    for (auto& rb : p_.robots) {
      const Status st = rb.robot->command(sig_.out.u.segment(rb.offset, rb.dof), dt_);
      if (!st) {
        fault(FaultCause::RobotRefused, rb.table + " refused the command: " + st.message());
        break;
      }
    }
  }
  sig_.u_sent = running() ? sig_.out.u : zero_;
  safety_.sent(sig_.u_sent);
}

// The cycle as it happened, stopped or not: its log.csv row, then the
// observers. A log that can no longer be written (disk full) stops the run:
// its outputs would no longer be what it did.
void ControlCycle::record() {
  if (record_.log.is_open()) {
    record_.schema.write_row(sig_, record_.log);
    if (!record_.log.ok()) fault(FaultCause::Output, record_.log.write_error());
  }
  // The frame only when an observer reads it: asking finishes its pixels.
  record_.observers.cycle(sig_, record_.observers.reads_frame() ? source_.frame() : nullptr);
}

// The simulated world (if any) moves on by one period, for the next cycle.
void ControlCycle::advance() {
  if (!running() || !p_.world) return;
  if (const Status st = p_.world->advance(sig_.t, dt_); !st) fault(FaultCause::World, "world: " + st.message());
}

}  // namespace softservo::host
