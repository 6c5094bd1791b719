// Robot checks: DOF, the velocity limit, the declared workspace, stop()
// bringing it to rest, and NaN / Inf commands refused with the robot held still.
#include "robot_support.hpp"

#include "softservo/conformance/allocation_counter.hpp"
#include "softservo/workspace.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

namespace softservo::conformance::detail {

namespace {

std::string vec(const Vector& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v(i));
  return s + "]";
}

void check_dof(const ComponentInfo& info, const Shape&, const Options& opt, Reporter& r) {
  std::string error;
  const Params defaults = configured_params(info, 0, opt);
  auto robot = started(info, defaults, opt, error);
  if (!robot) return r.skip("dof", "skipped: device absent (" + error + ")");
  const int n = robot->dof();
  Vector x(std::max(n, 1));
  bool ok = n > 0;
  if (ok) {
    x.setConstant(std::numeric_limits<double>::quiet_NaN());
    robot->read(x);
    ok = x.allFinite() && robot->dof() == n;
  }
  r.verdict(ok, "dof", fmt::format("dof() = {}; read() gave {}", n, x.allFinite() ? "finite x" : "non-finite x"),
            "dof() ≥ 1, constant, read() fills dof() finite values");
}

void check_robot_velocity_limit(const ComponentInfo& info, const Shape&, const Options& opt, Reporter& r) {
  std::string error;
  const Params defaults = configured_params(info, 0, opt);
  auto robot = started(info, defaults, opt, error);
  if (!robot) return r.skip("velocity-limit", "skipped: device absent (" + error + ")");
  const int n = robot->dof();
  if (n <= 0) return r.skip("velocity-limit", "not applicable: dof() = " + std::to_string(n) + " (see dof)");
  // Velocity limit: with a declared max_velocity parameter, set it; commands
  // above it must be refused or executed no faster than the limit.
  {
    double limit = robot->max_velocity();
    RobotUnderTest limited;
    if (const ParamSpec* spec = find_param(info, "max_velocity");
        spec && (spec->type() == ParamType::Double || spec->type() == ParamType::Doubles)) {
      Params p = defaults;
      limit = 0.5;
      if (spec->type() == ParamType::Double)
        p.set("max_velocity", limit);
      else
        p.set("max_velocity", Doubles(spec->size() > 0 ? static_cast<std::size_t>(spec->size()) : 1u, limit));
      limited = started(info, p, opt, error);
      if (!limited) {
        r.fail("velocity-limit", "does not start with max_velocity = 0.5: " + error, "starts");
      }
    }
    const bool limited_failed = find_param(info, "max_velocity") && !limited &&
                                (find_param(info, "max_velocity")->type() == ParamType::Double ||
                                 find_param(info, "max_velocity")->type() == ParamType::Doubles);
    Robot* rb = limited_failed ? nullptr : limited ? limited.robot.get() : robot.robot.get();
    if (limited_failed) {
      // reported above
    } else if (!std::isfinite(limit)) {
      r.skip("velocity-limit", "not applicable: max_velocity() is infinite and no max_velocity parameter is declared");
    } else if (rb) {
      const double reported = rb->max_velocity();
      Vector x0(n), x1(n);
      rb->read(x0);
      const Status st = rb->command(Vector::Constant(n, 2.0 * limit), kDt);
      rb->read(x1);
      const double speed = (x1 - x0).cwiseAbs().maxCoeff() / kDt;
      rb->stop();
      const bool ok = std::abs(reported - limit) <= 1e-12 * limit && speed <= limit * (1 + 1e-9);
      r.verdict(ok, "velocity-limit",
                fmt::format("max_velocity() = {}; a command of 2× the limit was {}, moving at {}", num(reported),
                            st ? "accepted" : "refused (" + st.message() + ")", num(speed)),
                fmt::format("reports {}; moves no faster than it", num(limit)));
    }
  }
}

// A declared workspace (softservo/workspace.hpp) is honest: well formed,
// the same when asked again, holding the robot's start, and x still inside
// it after commands that push towards each corner in turn (refused or
// executed, x must not leave).
void check_workspace(const ComponentInfo& info, const Shape&, const Options& opt, Reporter& r) {
  std::string error;
  auto robot = started(info, configured_params(info, 0, opt), opt, error);
  if (!robot) return r.skip("workspace", "skipped: device absent (" + error + ")");
  const int n = robot->dof();
  if (n <= 0) return r.skip("workspace", "not applicable: dof() = " + std::to_string(n) + " (see dof)");
  const auto* ws = dynamic_cast<const Workspace*>(robot.robot.get());
  if (!ws) return r.skip("workspace", "not applicable: declares no workspace (softservo/workspace.hpp)");
  const double inf = std::numeric_limits<double>::infinity();
  Vector lo = Vector::Constant(n, -inf), hi = Vector::Constant(n, inf), lo2 = lo, hi2 = hi;
  ws->workspace(lo, hi);
  ws->workspace(lo2, hi2);
  bool formed = true;
  for (int i = 0; i < n; ++i) formed = formed && !std::isnan(lo(i)) && !std::isnan(hi(i)) && lo(i) <= hi(i);
  const bool constant = lo == lo2 && hi == hi2;
  auto inside = [&](const Vector& x) {
    for (int i = 0; i < n; ++i)
      if (!(lo(i) <= x(i) && x(i) <= hi(i))) return false;
    return true;
  };
  Vector x(n);
  robot->read(x);
  const bool start_inside = inside(x);
  // Push towards the upper, then the lower corner, 20 periods each.
  const double speed = std::isfinite(robot->max_velocity()) ? 0.5 * robot->max_velocity() : 0.05;
  bool stayed = true;
  for (const double sign : {1.0, -1.0}) {
    const Vector u = Vector::Constant(n, sign * speed);
    for (int k = 0; k < 20 && stayed; ++k) {
      if (!robot->command(u, kDt)) break;
      robot->read(x);
      stayed = inside(x);
    }
  }
  robot->stop();
  r.verdict(formed && constant && start_inside && stayed, "workspace",
            fmt::format("lo = {}, hi = {}: {}, {}; x at start {} it, after commands towards its corners {}", vec(lo),
                        vec(hi), formed ? "well formed" : "not lo ≤ hi", constant ? "constant" : "changed",
                        start_inside ? "inside" : "outside", stayed ? "inside" : "outside (x = " + vec(x) + ")"),
            "lo ≤ hi, constant, x inside from the start and after every command");
}

void check_stop(const ComponentInfo& info, const Shape&, const Options& opt, Reporter& r) {
  std::string error;
  auto robot = started(info, configured_params(info, 0, opt), opt, error);
  if (!robot) return r.skip("stop", "skipped: device absent (" + error + ")");
  const int n = robot->dof();
  if (n <= 0) return r.skip("stop", "not applicable: dof() = " + std::to_string(n) + " (see dof)");
  // stop(): after motion, the robot is at rest — x does not change while
  // time passes, nor on a zero command.
  {
    const double speed = std::isfinite(robot->max_velocity()) ? 0.5 * robot->max_velocity() : 0.05;
    const Vector u = Vector::Constant(n, speed);
    bool moved_ok = true;
    for (int k = 0; k < 10; ++k) moved_ok = robot->command(u, kDt).is_ok() && moved_ok;
    const Status s1 = robot->stop();
    Vector a(n), b(n), c(n);
    robot->read(a);
    std::this_thread::sleep_for(std::chrono::milliseconds(60));
    robot->read(b);
    const Status s0 = robot->command(Vector::Zero(n), kDt);
    robot->read(c);
    const Status s2 = robot->stop();
    const double drift = std::max((b - a).cwiseAbs().maxCoeff(), (c - a).cwiseAbs().maxCoeff());
    const bool ok = s1.is_ok() && s2.is_ok() && drift == 0.0;
    r.verdict(ok, "stop",
              fmt::format("after 10 commands at {} {}: stop() {}, then moved {} in 60 ms and a zero command; "
                          "stop() again {}",
                          num(speed), moved_ok ? "(accepted)" : "(some refused)", s1 ? "ok" : "fault: " + s1.message(),
                          num(drift), s2 ? "ok" : "fault: " + s2.message()),
              "stop() ok, repeatable, and x unchanged afterwards (0)");
    (void)s0;
  }
}

void check_non_finite(const ComponentInfo& info, const Shape&, const Options& opt, Reporter& r) {
  std::string error;
  auto robot = started(info, configured_params(info, 0, opt), opt, error);
  if (!robot) return r.skip("non-finite", "skipped: device absent (" + error + ")");
  const int n = robot->dof();
  if (n <= 0) return r.skip("non-finite", "not applicable: dof() = " + std::to_string(n) + " (see dof)");
  // Non-finite commands: refused, and the robot does not move.
  {
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    std::string accepted;
    double moved = 0.0;
    for (double bad : {nan, inf, -inf}) {
      Vector u = Vector::Zero(n);
      u(n - 1) = bad;
      Vector a(n), b(n);
      robot->read(a);
      const Status st = robot->command(u, kDt);
      robot->read(b);
      if (st) accepted += (accepted.empty() ? "" : ", ") + num(bad);
      const double d = (b - a).allFinite() ? (b - a).cwiseAbs().maxCoeff() : inf;
      moved = std::max(moved, d);
    }
    const Status after = robot->stop();
    r.verdict(
        accepted.empty() && moved == 0.0 && after.is_ok(), "non-finite",
        fmt::format("commands with NaN, Inf, −Inf: {}; moved {}; stop() afterwards {}",
                    accepted.empty() ? "all refused" : "accepted " + accepted, num(moved), after ? "ok" : "fault"),
        "refused (fault), x unchanged, stop() still ok");
  }
}

void check_robot_no_alloc(const ComponentInfo& info, const Shape&, const Options& opt, Reporter& r) {
  if (!allocation_counter_ready(r, "no-alloc")) return;
  std::string error;
  auto robot = started(info, configured_params(info, 0, opt), opt, error);
  if (!robot) return r.skip("no-alloc", "skipped: device absent (" + error + ")");
  const int n = robot->dof();
  if (n <= 0) return r.skip("no-alloc", "not applicable: dof() = " + std::to_string(n) + " (see dof)");
  // The ok path only: a refusal carries a message (Status::fault allocates).
  const double speed = std::isfinite(robot->max_velocity()) ? 0.25 * robot->max_velocity() : 0.01;
  Vector x(n), u = Vector::Constant(n, speed), back = -u;
  Vector log_buffer(static_cast<Eigen::Index>(robot->log_columns().size()));
  robot->read(x);
  (void)robot->command(u, kDt);  // warm-up
  robot->log_values(log_buffer);
  int refused = 0;
  const AllocationCount count = count_allocations(
      [&] {
        for (int k = 0; k < 100; ++k) {
          robot->read(x);
          if (!robot->command(k % 2 ? back : u, kDt)) ++refused;
          robot->log_values(log_buffer);
        }
      },
      CountedThreads::Calling);
  robot->stop();
  if (refused > 0)
    return r.skip("no-alloc", fmt::format("not measured: {} of 100 commands at {} were refused", refused, num(speed)));
  report_allocations(r, "no-alloc", "100 cycles of read, command and log_values", count.allocations, count.frees,
                     count.bytes);
}

}  // namespace

std::vector<Check> robot_checks() {
  return {
      {"dof", "dof() is positive and constant, read() fills finite coordinates", check_dof},
      {"velocity-limit", "max_velocity() is reported and never exceeded", check_robot_velocity_limit},
      {"workspace", "a declared workspace holds the robot from the start and after commands", check_workspace},
      {"stop", "stop() brings the robot to rest, repeatably", check_stop},
      {"non-finite", "NaN / Inf commands are refused and the robot does not move", check_non_finite},
      {"no-alloc", "read, command (ok path) and log_values make no heap call (malloc level)", check_robot_no_alloc},
  };
}

}  // namespace softservo::conformance::detail
