// Conformance must fail this law on `deterministic` only: a PI law on Δη
// whose integral is advanced by the wall time between calls instead of
// in.dt, so two runs with the same inputs give other outputs. It is stable,
// finite and limited like a sound law.
#include <softservo/linalg.hpp>
#include <softservo/plugin.hpp>

#include <chrono>

namespace {

using namespace softservo;
using Clock = std::chrono::steady_clock;

class WallClockController final : public Controller {
 public:
  explicit WallClockController(const Context& ctx) : n_(std::max(ctx.robot_coordinates(), 1)), solver_(1) {}
  void reset(int m) override {
    solver_.resize(m, n_);
    y_ = Vector::Zero(m);
    integral_ = Vector::Zero(m);
    last_ = Clock::now();
  }
  void update(const ControlInput& in, ControlOutput& out) override {
    const auto now = Clock::now();
    // The bug: the clock, not in.dt (capped so that a pause cannot kick it).
    const double dt = std::min(std::chrono::duration<double>(now - last_).count(), in.dt);
    last_ = now;
    integral_ += in.error * dt;
    y_ = -1.0 * in.error - 0.1 * integral_;
    out.near_singular = solver_.solve(in.jacobian, y_, out.u);
    out.p = integral_;
    out.energy = 0.5 * in.error.squaredNorm();
  }

 private:
  int n_;
  RobustSolver solver_;
  Vector y_, integral_;
  Clock::time_point last_;
};

}  // namespace

SOFTSERVO_PLUGIN(wall_clock_controller_plugin,
                 softservo::describe<WallClockController>("broken_wall_clock", "1.0.0",
                                                          "PI law integrated with the wall clock", {}))
