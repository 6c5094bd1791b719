#include "mock_robot.hpp"

#include <softservo/settings.hpp>

#include <cmath>
#include <limits>

namespace softservo::testworld {

namespace {

struct MockSettings {
  int dof;
  Doubles initial_x;
  double max_velocity;
  Doubles workspace_min, workspace_max;

  static const SettingsSpec<MockSettings>& spec() {
    using S = MockSettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.field("dof", &S::dof).def(std::int64_t{2}).range(1, 12).doc("number of task coordinates this robot moves");
      // One per DOF of this robot (not per task coordinate): checked below.
      s.field("initial_x", &S::initial_x)
          .def(Doubles{0.0})
          .scalar_ok()
          .unit("x units")
          .doc("starting coordinates, one per DOF (or one for all)");
      s.field("max_velocity", &S::max_velocity)
          .def(std::numeric_limits<double>::infinity())
          .above(0.0)
          .unit("x units/s")
          .doc("largest |u_i| accepted; larger commands are refused, not clipped (clipping is the safety layer's job)");
      s.field("workspace_min", &S::workspace_min)
          .def(Doubles{-std::numeric_limits<double>::infinity()})
          .scalar_ok()
          .unit("x units")
          .doc("lower corner of the box x stays in, one per DOF (or one for all); a command leaving it is refused");
      s.field("workspace_max", &S::workspace_max)
          .def(Doubles{std::numeric_limits<double>::infinity()})
          .scalar_ok()
          .unit("x units")
          .doc("upper corner of the box x stays in, one per DOF (or one for all); a command leaving it is refused");
      s.alias("initial", "initial_x");  // its old name; `initial` is how broyden's estimate starts
      return s;
    }();
    return spec;
  }
};

}  // namespace

std::vector<ParamSpec> MockRobot::params() { return MockSettings::spec().params(); }

MockRobot::MockRobot(const Context& ctx) {
  const auto c = ctx.params.as<MockSettings>();
  max_velocity_ = c.max_velocity;
  const int n = c.dof;
  const Doubles& init = c.initial_x;
  if (init.empty() || (init.size() != 1 && static_cast<int>(init.size()) != n))
    throw ConfigError("initial_x",
                      "needs 1 or " + std::to_string(n) + " values (dof), got " + std::to_string(init.size()));
  x_.resize(n);
  for (int i = 0; i < n; ++i) x_(i) = init.size() == 1 ? init[0] : init[static_cast<std::size_t>(i)];
  v_ = Vector::Zero(n);
  lo_ = per_dof(c.workspace_min, n, "workspace_min");
  hi_ = per_dof(c.workspace_max, n, "workspace_max");
  for (int i = 0; i < n; ++i)
    if (!(lo_(i) <= x_(i) && x_(i) <= hi_(i)))
      throw ConfigError("initial_x", "initial_x[" + std::to_string(i) + "] is outside [workspace_min, workspace_max]");
}

Vector MockRobot::per_dof(const Doubles& v, int n, const char* key) {
  if (v.empty() || (v.size() != 1 && static_cast<int>(v.size()) != n))
    throw ConfigError(
        key, std::string("needs 1 or ") + std::to_string(n) + " values (dof), got " + std::to_string(v.size()));
  Vector out(n);
  for (int i = 0; i < n; ++i) out(i) = v.size() == 1 ? v[0] : v[static_cast<std::size_t>(i)];
  return out;
}

Status MockRobot::command(VectorCRef u, double dt) {
  if (u.size() != x_.size()) return Status::fault("command has the wrong size");
  if (!u.allFinite()) {
    v_.setZero();
    return Status::fault("non-finite velocity command refused");
  }
  // Exactly, as a robot server checks: the host clamps every command to the
  // limit, so even one ulp above it is a defect this must expose.
  if (u.cwiseAbs().maxCoeff() > max_velocity_) {
    v_.setZero();
    return Status::fault("velocity command above max_velocity refused");
  }
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    const double next = x_(i) + u(i) * dt;
    if (next < lo_(i) || next > hi_(i)) {
      v_.setZero();
      return Status::fault("velocity command leaving the workspace refused");
    }
  }
  v_ = u;
  x_ += v_ * dt;
  ++commands_;
  return Status::ok();
}

Status MockRobot::stop() {
  v_.setZero();
  return Status::ok();
}

std::vector<std::string> MockRobot::log_columns() const { return {}; }

}  // namespace softservo::testworld
