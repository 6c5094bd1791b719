// Conformance must fail this robot on `stop` only. It stands in for hardware
// that keeps its last commanded velocity between commands (x advances with
// wall time on every read), and its stop() reports success without zeroing
// that velocity. It honours its limit and refuses non-finite commands.
#include <softservo/plugin.hpp>

#include <chrono>

namespace {

using namespace softservo;
using Clock = std::chrono::steady_clock;

class UnstoppableRobot final : public Robot {
 public:
  explicit UnstoppableRobot(const Context&) : x_(Vector::Zero(2)), v_(Vector::Zero(2)), last_(Clock::now()) {}
  int dof() const override { return 2; }
  void start() override { last_ = Clock::now(); }
  void read(VectorRef x) override {
    const auto now = Clock::now();
    x_ += v_ * std::chrono::duration<double>(now - last_).count();
    last_ = now;
    x = x_;
  }
  Status command(VectorCRef u, double dt) override {
    read(scratch_);  // a member: [loop] calls must not allocate
    // A refused command holds the robot at rest, as the contract asks.
    if (!u.allFinite()) return v_.setZero(), Status::fault("non-finite command refused");
    if (u.cwiseAbs().maxCoeff() > 0.2) return v_.setZero(), Status::fault("command above 0.2 refused");
    v_ = u;  // held until the next command, as the hardware does
    (void)dt;
    return Status::ok();
  }
  Status stop() override { return Status::ok(); }  // the bug: v_ keeps its value
  double max_velocity() const override { return 0.2; }

 private:
  Vector x_, v_, scratch_ = Vector::Zero(2);
  Clock::time_point last_;
};

}  // namespace

SOFTSERVO_PLUGIN(unstoppable_robot_plugin,
                 softservo::describe<UnstoppableRobot>("broken_unstoppable", "1.0.0",
                                                       "robot whose stop() does not stop it", {}))
