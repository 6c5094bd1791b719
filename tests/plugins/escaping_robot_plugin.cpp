// Conformance must fail this robot on `workspace` only. It declares the
// workspace [-0.002, 0.002] per coordinate but integrates every command it
// accepts without looking at it, so a few periods of motion take x outside
// the box it declared — the defect of a driver whose limits table and whose
// firmware disagree. It honours its speed limit, stops, and refuses
// non-finite commands.
#include <softservo/plugin.hpp>
#include <softservo/workspace.hpp>

namespace {

using namespace softservo;

class EscapingRobot final : public Robot, public Workspace {
 public:
  explicit EscapingRobot(const Context&) : x_(Vector::Zero(2)) {}
  int dof() const override { return 2; }
  void start() override {}
  void read(VectorRef x) override { x = x_; }
  Status command(VectorCRef u, double dt) override {
    if (!u.allFinite()) return Status::fault("non-finite command refused");
    if (u.cwiseAbs().maxCoeff() > 0.2) return Status::fault("command above 0.2 refused");
    x_ += u * dt;  // the bug: nothing keeps x inside the declared box
    return Status::ok();
  }
  Status stop() override { return Status::ok(); }
  double max_velocity() const override { return 0.2; }
  void workspace(VectorRef lo, VectorRef hi) const noexcept override {
    lo.setConstant(-0.002);
    hi.setConstant(0.002);
  }

 private:
  Vector x_;
};

}  // namespace

SOFTSERVO_PLUGIN(escaping_robot_plugin,
                 softservo::describe<EscapingRobot>("broken_escaping", "1.0.0",
                                                    "robot that leaves the workspace it declares", {}))
