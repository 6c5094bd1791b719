// Robot checks against the author's peer (Options::peer): a peer that dies
// or hangs is a fault within the driver's declared timeout, a silent peer's
// last state is not passed off as fresh, start() gives up within 100 ms of
// a stop request, and nothing is commanded after stop(). Without a peer
// each is a SKIP saying so. And, peer or not: x follows the accepted
// commands.
#include "robot_support.hpp"

#include <softservo/interrupt.hpp>

#include <chrono>
#include <cmath>
#include <thread>

namespace softservo::conformance::detail {

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kWarmCycles = 25;

// A started driver and its peer, or a SKIP of `check` saying why not.
struct Rig {
  RobotUnderTest rut;
  Params params;
  int n = 0;
  double timeout = 1.0;
  std::string timeout_how;
};

// `needs_peer`: the check plays with the peer (kills, stops, reads it);
// without, it drives the robot alone (an in-process simulator has no peer).
bool make_rig(const ComponentInfo& info, const Options& opt, Reporter& r, const char* check, Rig& rig,
              bool needs_peer = true) {
  if (needs_peer && opt.peer.empty()) {
    r.skip(check,
           "needs a peer: conformance --peer \"CMD ...\" (e.g. softservo-robot-server --socket {dir}/robot.sock)");
    return false;
  }
  std::string error;
  rig.params = configured_params(info, 0, opt);
  rig.rut = started(info, rig.params, opt, error);
  if (!rig.rut) {
    r.skip(check,
           std::string(opt.peer.empty() ? "skipped: device absent (" : "skipped: does not start against the peer (") +
               error + ")");
    return false;
  }
  rig.n = rig.rut->dof();
  rig.timeout = declared_timeout(info, rig.params, rig.timeout_how);
  if (rig.n <= 0) {
    r.skip(check, "not applicable: dof() = " + std::to_string(rig.n) + " (see dof)");
    return false;
  }
  return true;
}

double modest_speed(const Robot& robot) {
  const double limit = robot.max_velocity();
  return std::isfinite(limit) && limit > 0 ? 0.25 * limit : 0.05;
}

// Commands a small velocity on the first axis for `cycles` periods of real
// time (one command per period, as the host's wall clock paces it). False
// when a command was refused or a call did not return within `bound`.
bool command_for(Rig& rig, WatchedCalls& calls, int cycles, double bound, double speed = -1) {
  Vector u = Vector::Zero(rig.n), x(rig.n);
  u(0) = speed >= 0 ? speed : modest_speed(*rig.rut.robot);
  const auto t0 = Clock::now();
  for (int k = 0; k < cycles; ++k) {
    Status st;
    if (!calls.run(bound, [&] {
          rig.rut->read(x);
          st = rig.rut->command(u, kDt);
        }))
      return false;
    if (!st) return false;
    std::this_thread::sleep_until(t0 + std::chrono::duration<double>((k + 1) * kDt));
  }
  return true;
}

// After the peer was killed or stopped: commands until the driver faults or
// `give_up` s pass. `blocked` when a call did not return within `bound`.
struct AfterLoss {
  double fault_after = -1.0;    // s from the loss to the first fault (-1: none)
  double last_ok_after = -1.0;  // s from the loss to the last command that returned ok
  double longest_call = 0.0;
  bool blocked = false;
  std::string fault;
};

AfterLoss command_after_loss(Rig& rig, WatchedCalls& calls, double bound, double give_up) {
  AfterLoss out;
  Vector u = Vector::Zero(rig.n), x(rig.n);
  u(0) = modest_speed(*rig.rut.robot);
  const auto lost = Clock::now();
  while (seconds_since(lost) < give_up) {
    Status st;
    const auto call = Clock::now();
    if (!calls.run(bound, [&] {
          rig.rut->read(x);
          st = rig.rut->command(u, kDt);
        })) {
      out.blocked = true;
      out.longest_call = seconds_since(call);
      return out;
    }
    out.longest_call = std::max(out.longest_call, seconds_since(call));
    if (!st) {
      out.fault_after = seconds_since(lost);
      out.fault = st.message();
      return out;
    }
    out.last_ok_after = seconds_since(lost);
    std::this_thread::sleep_for(std::chrono::duration<double>(kDt));
  }
  return out;
}

void check_peer_timeout(const ComponentInfo& info, const Shape&, const Options& opt, Reporter& r) {
  const char* check = "peer-timeout";
  Rig dies, hangs;
  if (!make_rig(info, opt, r, check, dies)) return;
  const double bound = with_margin(dies.timeout);
  const std::string expected = fmt::format(
      "a fault within the declared timeout ({}; ≤ {} s with the margin) of the peer's death, and no call blocking "
      "longer than that while it dies or hangs",
      dies.timeout_how, num(bound));
  WatchedCalls calls;
  if (!command_for(dies, calls, kWarmCycles, bound))
    return calls.stuck() ? (dies.rut.abandon(), r.fail(check, "a call blocked before the peer was touched", expected))
                         : r.skip(check, "not measured: a command was refused while the peer was alive");
  dies.rut.peer->kill();
  const AfterLoss d = command_after_loss(dies, calls, bound, 3 * bound + 1);
  if (d.blocked) {
    dies.rut.abandon();
    return r.fail(check, fmt::format("peer killed (SIGKILL): a call had not returned after {} s", num(d.longest_call)),
                  expected);
  }
  if (d.fault_after < 0 || d.fault_after > bound)
    return r.fail(check,
                  d.fault_after < 0
                      ? fmt::format("peer killed (SIGKILL): command() still ok {} s later", num(d.last_ok_after))
                      : fmt::format("peer killed (SIGKILL): the fault came {} s later", num(d.fault_after)),
                  expected);
  dies.rut.robot->stop();
  if (!make_rig(info, opt, r, check, hangs)) return;
  WatchedCalls hang_calls;
  (void)command_for(hangs, hang_calls, kWarmCycles, bound);  // a refusal here still leaves the hang to watch
  if (hang_calls.stuck())
    return hangs.rut.abandon(), r.fail(check, "a call blocked before the peer was touched", expected);
  hangs.rut.peer->freeze();
  const AfterLoss h = command_after_loss(hangs, hang_calls, bound, bound + 0.5);
  if (h.blocked || hang_calls.stuck()) {
    hangs.rut.abandon();
    return r.fail(check, fmt::format("peer stopped (SIGSTOP): a call had not returned after {} s", num(h.longest_call)),
                  expected);
  }
  hangs.rut.peer->thaw();
  hangs.rut.robot->stop();
  r.pass(check,
         fmt::format("peer killed: fault after {} s ({}); peer stopped: longest call {} s", num(d.fault_after), d.fault,
                     num(h.longest_call)),
         expected);
}

void check_stale_state(const ComponentInfo& info, const Shape&, const Options& opt, Reporter& r) {
  const char* check = "stale-state";
  Rig rig;
  if (!make_rig(info, opt, r, check, rig)) return;
  const double bound = with_margin(rig.timeout);
  const std::string expected = fmt::format(
      "once the peer falls silent, command() faults within the declared timeout ({}; ≤ {} s with the "
      "margin) instead of going on with its last state",
      rig.timeout_how, num(bound));
  WatchedCalls calls;
  if (!command_for(rig, calls, kWarmCycles, bound)) {
    if (calls.stuck()) rig.rut.abandon();
    return r.skip(check, "not measured: a command was refused or blocked while the peer was alive (see peer-timeout)");
  }
  rig.rut.peer->freeze();
  const AfterLoss a = command_after_loss(rig, calls, bound, 3 * bound + 1);
  if (a.blocked) {
    rig.rut.abandon();
    return r.skip(check,
                  fmt::format("not measured: a call blocked for {} s on the silent peer (peer-timeout judges it)",
                              num(a.longest_call)));
  }
  rig.rut.peer->thaw();
  rig.rut.robot->stop();
  const bool ok = a.fault_after >= 0 && a.fault_after <= bound;
  r.verdict(ok, check,
            a.fault_after < 0
                ? fmt::format("peer stopped (SIGSTOP): command() still returned ok {} s later, its state reported "
                              "as fresh",
                              num(a.last_ok_after))
                : fmt::format("peer stopped (SIGSTOP): fault after {} s ({})", num(a.fault_after), a.fault),
            expected);
}

// One axis, one direction: x moved by `moved`, the commands asked for
// between `commanded` (their sum of u·dt) and `paced` (u × the wall time
// they spanned: a peer that integrates in real time).
struct Leg {
  int axis = 0;
  double sign = 1, commanded = 0, paced = 0;
  Vector moved;
};

std::string judge_leg(const Leg& l, double tol) {
  const double along = l.sign * l.moved(l.axis);
  const double lo = (1 - tol) * std::min(l.commanded, l.paced), hi = (1 + tol) * std::max(l.commanded, l.paced);
  double across = 0;
  for (int j = 0; j < l.moved.size(); ++j)
    if (j != l.axis) across = std::max(across, std::abs(l.moved(j)));
  if (along >= lo && along <= hi && across <= tol * l.commanded) return "";
  return fmt::format("axis {} {}: moved {} along it (expected {} to {}) and {} across", l.axis, l.sign > 0 ? "+" : "−",
                     num(along), num(lo), num(hi), num(across));
}

void check_follows(const ComponentInfo& info, const Shape&, const Options& opt, Reporter& r) {
  const char* check = "follows";
  Rig rig;
  if (!make_rig(info, opt, r, check, rig, false)) return;
  const double tol = follow_tolerance(info), bound = with_margin(rig.timeout);
  const double speed = std::isfinite(rig.rut->max_velocity()) ? 0.5 * rig.rut->max_velocity() : 0.05;
  const std::string expected = fmt::format(
      "each axis, both ways, 50 commands at {}: x moves along it by their integral within ±{} (trait "
      "follow-tolerance), and by at most {} of it across",
      num(speed), num(tol), num(tol));
  WatchedCalls calls;
  std::string bad;
  for (int axis = 0; axis < std::min(rig.n, 6) && bad.empty(); ++axis)
    for (double sign : {1.0, -1.0}) {
      Leg leg{axis, sign, 0, 0, Vector::Zero(rig.n)};
      Vector x0(rig.n), x1(rig.n), u = Vector::Zero(rig.n);
      u(axis) = sign * speed;
      rig.rut->read(x0);
      const auto t0 = Clock::now();
      int k = 0;
      for (; k < 50; ++k) {
        Status st;
        if (!calls.run(bound, [&] { st = rig.rut->command(u, kDt); }) || !st) break;
        std::this_thread::sleep_until(t0 + std::chrono::duration<double>((k + 1) * kDt));
      }
      if (calls.stuck()) return rig.rut.abandon(), r.fail(check, "a command blocked (see peer-timeout)", expected);
      if (k < 50)
        return r.fail(check, fmt::format("command {} at {} on axis {} refused", k, num(u(axis)), axis), expected);
      leg.paced = speed * seconds_since(t0);
      leg.commanded = speed * 50 * kDt;
      rig.rut->stop();
      rig.rut->read(x1);
      leg.moved = x1 - x0;
      bad = judge_leg(leg, tol);
      if (!bad.empty()) break;
    }
  r.verdict(bad.empty(), check, bad.empty() ? fmt::format("{} axes followed both ways", std::min(rig.n, 6)) : bad,
            expected);
}

void check_start_interrupt(const ComponentInfo& info, const Shape&, const Options& opt, Reporter& r) {
  const char* check = "start-interrupt";
  constexpr double kLimit = 0.1;
  const std::string expected =
      "start() returns (throwing softservo::Interrupted) within 100 ms of a stop request "
      "(softservo/interrupt.hpp) while it waits for a silent peer";
  if (opt.peer.empty())
    return r.skip(check, "needs a peer: conformance --peer \"CMD ...\" (a silent peer makes start() wait)");
  std::string error;
  RobotUnderTest rut = started(info, configured_params(info, 0, opt), opt, error, false);
  if (!rut) return r.skip(check, "skipped: " + error);
  rut.peer->freeze();
  clear_stop_request();
  WatchedCalls calls;
  std::string outcome;
  const auto t0 = Clock::now();
  if (calls.run(0.3, [&] {
        try {
          rut->start();
          outcome = "returned";
        } catch (const std::exception& e) {
          outcome = std::string("threw: ") + e.what();
        }
      })) {
    return r.skip(check, fmt::format("not measured: start() did not wait for the silent peer ({} after {} s)", outcome,
                                     num(seconds_since(t0))));
  }
  const auto asked = Clock::now();
  request_stop();
  const bool returned = calls.wait(5.0);
  const double took = seconds_since(asked);
  clear_stop_request();
  if (!returned) {
    rut.abandon();
    return r.fail(check, fmt::format("start() had not returned {} s after the stop request", num(took)), expected);
  }
  rut.peer->thaw();
  r.verdict(took <= kLimit, check, fmt::format("start() {} {} s after the stop request", outcome, num(took)), expected);
}

void check_quiet_after_stop(const ComponentInfo& info, const Shape&, const Options& opt, Reporter& r) {
  const char* check = "quiet-after-stop";
  Rig rig;
  if (!make_rig(info, opt, r, check, rig)) return;
  const std::string expected =
      "no motion command reaches the peer after stop() returned (300 ms watched, reads "
      "going on), until the next command()";
  WatchedCalls calls;
  const double bound = with_margin(rig.timeout);
  if (!command_for(rig, calls, kWarmCycles, bound)) {
    if (calls.stuck()) rig.rut.abandon();
    return r.skip(check, "not measured: a command was refused or blocked (see peer-timeout)");
  }
  const Status st = rig.rut->stop();
  Vector x(rig.n);
  const auto t0 = Clock::now();
  while (seconds_since(t0) < 0.3) {
    rig.rut->read(x);
    std::this_thread::sleep_for(std::chrono::duration<double>(kDt));
  }
  const auto lines = rig.rut.peer->lines();
  long last_stop = -1, commands = 0, after = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].rfind("stop", 0) == 0) last_stop = static_cast<long>(i), after = 0;
    if (lines[i].rfind("command", 0) == 0) ++commands, ++after;
  }
  if (commands == 0)
    return r.skip(check,
                  "the peer reports no commands: a peer that prints `command` per motion command and `stop` "
                  "per stop request on stdout (softservo-robot-server --report) lets the kit see them");
  if (last_stop < 0)
    return r.fail(check, fmt::format("stop() {}: the peer received no stop request", st ? "ok" : "failed"), expected);
  r.verdict(after == 0, check, fmt::format("{} commands before stop(), {} after it", commands - after, after),
            expected);
}

}  // namespace

std::vector<Check> robot_peer_checks() {
  return {
      {"peer-timeout",
       "(with --peer) a peer that dies is a fault within the driver's read_timeout; no call blocks "
       "past it while the peer dies or hangs",
       check_peer_timeout},
      {"stale-state",
       "(with --peer) a silent peer's last state is not reported as fresh: command() faults within "
       "read_timeout",
       check_stale_state},
      {"follows", "x follows accepted commands, direction and magnitude, within follow-tolerance", check_follows},
      {"start-interrupt", "(with --peer) start() waiting for a silent peer returns within 100 ms of a stop request",
       check_start_interrupt},
      {"quiet-after-stop", "(with a reporting peer) no motion command goes out after stop()", check_quiet_after_stop},
  };
}

}  // namespace softservo::conformance::detail
