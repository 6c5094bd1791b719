// sim.arm: the simulated TX-60 arm, resolved-rate control of its tool point.
#include "sim/arm.hpp"

#include "settings_vectors.hpp"

#include <softservo/error.hpp>
#include <softservo/settings.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace softservo::sim {

using detail::kDeg;
using detail::to_doubles;
using detail::vec3;
using detail::vec6;
using softservo::ConfigError;
using softservo::Doubles;
using softservo::ParamSpec;
using softservo::SettingsSpec;
using softservo::Status;

namespace {

struct ArmSettings;
// How the arm follows u: the pseudo-inverse's damping, the hold, the limits on speed and lag.
void declare_following(SettingsSpec<ArmSettings>& s);

struct ArmSettings {
  softservo::Strings axes;
  int grasp;
  Doubles base;
  double base_yaw_deg;
  double tool_offset;
  Doubles home;
  Doubles q_seed_deg;
  Doubles joint_min_deg;
  Doubles joint_max_deg;
  Doubles joint_speed_deg;
  double ik_damping;
  double singular_threshold;
  double hold_gain;
  double max_speed;
  double max_lag;
  double max_lag_deg;
  bool log;

  static const SettingsSpec<ArmSettings>& spec() {
    using S = ArmSettings;
    static const auto spec = [] {
      const ArmGeometry g = ArmGeometry::tx60();
      SettingsSpec<S> s;
      s.field("axes", &S::axes)
          .def(softservo::Strings{"x", "y"})
          .one_of({"x", "y", "z"})
          .doc(
              "tool-point axes (world frame) exposed as x, in this order; the others and the tool orientation "
              "are held");
      s.field("grasp", &S::grasp)
          .def(std::int64_t{0})
          .range(-1, 63)
          .doc("index into world.object.grasps of the region this arm holds (-1: none)");
      s.field("base", &S::base).def(Doubles{0, 0, 0}).size(3).unit("m").doc("base position in the world");
      s.field("base_yaw_deg", &S::base_yaw_deg)
          .def(0.0)
          .range(-180, 180)
          .unit("deg")
          .doc("base rotation about world z");
      s.field("tool_offset", &S::tool_offset)
          .def(g.tool_offset)
          .range(0, 1)
          .unit("m")
          .doc("tool point (gripper centre) distance from the flange along its z axis");
      s.field("home", &S::home)
          .def(Doubles{0.40, 0.0, 0.35})
          .size(3)
          .unit("m")
          .doc("initial tool position when grasp = -1 (tool pointing down)");
      s.field("q_seed_deg", &S::q_seed_deg)
          .def(Doubles{0, 20, 110, 0, 50, 0})
          .size(6)
          .unit("deg")
          .doc("seed of the inverse kinematics that finds the initial joint angles");
      s.field("joint_min_deg", &S::joint_min_deg)
          .def(to_doubles(g.q_min, 1 / kDeg))
          .size(6)
          .unit("deg")
          .doc("lower joint limits (TX-60)");
      s.field("joint_max_deg", &S::joint_max_deg)
          .def(to_doubles(g.q_max, 1 / kDeg))
          .size(6)
          .unit("deg")
          .doc("upper joint limits (TX-60)");
      s.field("joint_speed_deg", &S::joint_speed_deg)
          .def(to_doubles(g.qd_max, 1 / kDeg))
          .size(6)
          .above(0)
          .unit("deg/s")
          .doc("joint speed limits (TX-60); faster joint rates are scaled down together");
      declare_following(s);
      s.field("log", &S::log)
          .def(false)
          .doc("add per-cycle log columns: joint angles (rad), smallest singular value, the tool's lag (m, deg)");
      // Its old name; `damping` is a control law's C everywhere else.
      s.alias("damping", "ik_damping");
      return s;
    }();
    return spec;
  }
};

void declare_following(SettingsSpec<ArmSettings>& s) {
  using S = ArmSettings;
  s.field("ik_damping", &S::ik_damping).def(0.02).at_least(0).doc("largest damping λ of the pseudo-inverse");
  s.field("singular_threshold", &S::singular_threshold)
      .def(0.04)
      .above(0)
      .doc("smallest singular value of J below which damping starts");
  s.field("hold_gain", &S::hold_gain)
      .def(10.0)
      .range(0, 200)
      .unit("1/s")
      .doc("feedback gain that holds the pose (held axes, orientation) and removes integration drift");
  s.field("max_speed", &S::max_speed).def(0.25).above(0).unit("m/s").doc("largest accepted |u_i|");
  s.field("max_lag", &S::max_lag)
      .def(0.005)
      .at_least(0)
      .unit("m")
      .doc(
          "largest distance of the tool point from where the commands put it before the arm stops on a "
          "fault (the command left the arm's reach, met a singularity or outran the joints); 0 = no limit");
  s.field("max_lag_deg", &S::max_lag_deg)
      .def(2.0)
      .at_least(0)
      .unit("deg")
      .doc("the same for the held orientation; 0 = no limit");
}

}  // namespace

std::vector<ParamSpec> SimArm::params() { return ArmSettings::spec().params(); }

SimArm::SimArm(const softservo::Context& ctx) : world_(world_of(ctx, "sim.arm")) {
  const auto conf = ctx.params.as<ArmSettings>();
  for (const auto& a : conf.axes) axes_.push_back(a[0] - 'x');
  if (axes_.empty()) throw ConfigError("axes", "sim.arm: axes must name at least one of x, y, z");
  for (std::size_t i = 0; i < axes_.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (axes_[i] == axes_[j]) throw ConfigError("axes", "sim.arm: axes must not repeat");
  grasp_ = conf.grasp;
  ArmGeometry g = ArmGeometry::tx60();
  g.base = Eigen::Translation3d(vec3(conf.base, "base")) *
           Eigen::AngleAxisd(conf.base_yaw_deg * kDeg, Eigen::Vector3d::UnitZ());
  g.tool_offset = conf.tool_offset;
  g.q_min = vec6(conf.joint_min_deg, "joint_min_deg", kDeg);
  g.q_max = vec6(conf.joint_max_deg, "joint_max_deg", kDeg);
  g.qd_max = vec6(conf.joint_speed_deg, "joint_speed_deg", kDeg);
  kin_ = ArmKinematics(g);
  max_speed_ = conf.max_speed;
  damping_ = conf.ik_damping;
  singular_eps_ = conf.singular_threshold;
  hold_gain_ = conf.hold_gain;
  max_lag_ = conf.max_lag;
  max_lag_rad_ = conf.max_lag_deg * kDeg;
  log_ = conf.log;

  check_grasp_exists(world_, grasp_, "sim.arm");
  auto& body = world_.body();
  // Initial pose: tool at the grasp centre, pointing down, x along world x.
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  target.translation() = grasp_ >= 0 ? body.grasp_center(grasp_) : vec3(conf.home, "home");
  if (grasp_ >= 0) shaft_from_ = body.grasp_box(grasp_).max().z() + 0.006 - body.grasp_center(grasp_).z();
  const Vector6d seed = vec6(conf.q_seed_deg, "q_seed_deg", kDeg);
  if (!kin_.inverse(target, seed, q_)) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "sim.arm: cannot reach the initial tool position (%.3f, %.3f, %.3f) m within the "
                  "joint limits (try another base or q_seed_deg)",
                  target.translation().x(), target.translation().y(), target.translation().z());
    throw softservo::Error(buf);
  }
  T0_ = T_ = kin_.forward(q_);
  // A bound on the tool point's distance from the shoulder (joint 2's axis
  // sits d0 above the base): every link length and offset after it, and the tool.
  double reach = g.tool_offset;
  for (int i = 0; i < 6; ++i)
    reach += std::abs(g.a[static_cast<std::size_t>(i)]) + (i > 0 ? std::abs(g.d[static_cast<std::size_t>(i)]) : 0.0);
  const Eigen::Vector3d shoulder = g.base * Eigen::Vector3d(0, 0, g.d[0]);
  reach_lo_ = shoulder.array() - reach;
  reach_hi_ = shoulder.array() + reach;
  p_des_ = T_.translation();
  R_des_ = T_.linear();
  world_.attach(this);
}

SimArm::~SimArm() { world_.detach(this); }

void SimArm::workspace(softservo::VectorRef lo, softservo::VectorRef hi) const noexcept {
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    lo[static_cast<Eigen::Index>(i)] = reach_lo_[axes_[i]];
    hi[static_cast<Eigen::Index>(i)] = reach_hi_[axes_[i]];
  }
}

void SimArm::read(softservo::VectorRef x) {
  for (std::size_t i = 0; i < axes_.size(); ++i) x[static_cast<Eigen::Index>(i)] = T_.translation()[axes_[i]];
}

Status SimArm::command(softservo::VectorCRef u, double dt) {
  if (u.size() != dof()) return Status::fault("sim.arm: command has the wrong size");
  if (!u.allFinite()) {
    stop();
    return Status::fault("sim.arm: refused a non-finite velocity command");
  }
  if (!(dt > 0) || !std::isfinite(dt)) return Status::fault("sim.arm: non-positive period");
  Eigen::Isometry3d T;
  Matrix6d J;
  kin_.forward_and_jacobian(q_, T, J);
  Vector6d twist;
  twist.head<3>() = hold_gain_ * (p_des_ - T.translation());
  for (std::size_t i = 0; i < axes_.size(); ++i) twist[axes_[i]] += u[static_cast<Eigen::Index>(i)];
  twist.tail<3>() = hold_gain_ * orientation_error(R_des_, T.linear());
  Vector6d qd;
  sigma_min_ = damped_pseudo_inverse_solve(J, twist, damping_, singular_eps_, qd);
  double scale = 1.0;
  for (int i = 0; i < 6; ++i) scale = std::max(scale, std::abs(qd[i]) / kin_.geometry().qd_max[i]);
  if (scale > 1.0) {
    qd /= scale;
    ++saturations_;
  }
  const Vector6d q_next = q_ + qd * dt;
  const auto& g = kin_.geometry();
  for (int i = 0; i < 6; ++i)
    if (q_next[i] < g.q_min[i] || q_next[i] > g.q_max[i]) {
      qd_.setZero();
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "sim.arm: refused: joint %d would leave its limits (%.2f deg, allowed [%.2f, %.2f])", i + 1,
                    q_next[i] / kDeg, g.q_min[i] / kDeg, g.q_max[i] / kDeg);
      return Status::fault(buf);
    }
  qd_ = qd;
  q_ = q_next;
  T_ = kin_.forward(q_);
  for (std::size_t i = 0; i < axes_.size(); ++i) p_des_[axes_[i]] += u[static_cast<Eigen::Index>(i)] * dt;
  return check_lag(scale > 1.0);
}

Status SimArm::check_lag(bool saturated) {
  // Resolved rate follows u through its feed-forward, so the tool point
  // stays within a fraction of a millimetre of the commanded pose; a lag
  // that grows means the arm cannot do what it is told. Left alone, the
  // tool would slide along the edge of its reach (elbow stretched) in a
  // direction nobody commanded, and an estimator would learn from that
  // motion as if the law had chosen it.
  lag_ = p_des_ - T_.translation();
  turn_lag_ = orientation_error(R_des_, T_.linear()).norm();
  const bool far = max_lag_ > 0.0 && lag_.norm() > max_lag_;
  const bool turned = max_lag_rad_ > 0.0 && turn_lag_ > max_lag_rad_;
  if (!far && !turned) return Status::ok();
  const char* why = sigma_min_ < singular_eps_ ? "near a singularity (elbow stretched: out of reach, or wrist aligned)"
                    : saturated                ? "beyond the joints' speed limits"
                                               : "blocked";
  char buf[320];
  if (far)
    std::snprintf(buf, sizeof buf,
                  "sim.arm: the tool point is %.1f mm from its command (x %+.1f, y %+.1f, z %+.1f mm), beyond "
                  "max_lag = %.1f mm: the arm cannot follow, %s (smallest singular value %.2g); held",
                  1e3 * lag_.norm(), 1e3 * lag_.x(), 1e3 * lag_.y(), 1e3 * lag_.z(), 1e3 * max_lag_, why, sigma_min_);
  else
    std::snprintf(buf, sizeof buf,
                  "sim.arm: the tool is turned %.2f deg from its held orientation, beyond max_lag_deg = %.2f: the "
                  "arm cannot follow, %s (smallest singular value %.2g); held",
                  turn_lag_ / kDeg, max_lag_rad_ / kDeg, why, sigma_min_);
  stop();
  return Status::fault(buf);
}

Status SimArm::stop() {
  qd_.setZero();
  p_des_ = T_.translation();
  R_des_ = T_.linear();
  lag_.setZero();  // held where it is: nothing commanded is outstanding
  turn_lag_ = 0.0;
  return Status::ok();
}

std::vector<std::string> SimArm::log_columns() const {
  if (!log_) return {};
  return {"arm_q1", "arm_q2", "arm_q3", "arm_q4", "arm_q5", "arm_q6", "arm_sigma_min", "arm_lag", "arm_lag_deg"};
}

void SimArm::log_values(softservo::VectorRef out) const {
  if (!log_) return;
  out.head<6>() = q_;
  out[6] = sigma_min_;
  out[7] = lag_.norm();
  out[8] = turn_lag_ / kDeg;
}

Eigen::Isometry3d SimArm::grasp_motion(const double* delta) const {
  Eigen::Isometry3d M = T_ * T0_.inverse();
  if (delta)
    for (std::size_t i = 0; i < axes_.size(); ++i) M.translation()[axes_[i]] += delta[i];
  return M;
}

void SimArm::add_gripper_boxes(std::vector<SolidBox>& out) const {
  const double off = kin_.geometry().tool_offset;
  if (off > shaft_from_ + 1e-3) {  // the gripper body between the jaws and the flange
    SolidBox b;
    b.pose = T_ * Eigen::Translation3d(0, 0, -(shaft_from_ + off) / 2);
    b.half = {0.011, 0.011, (off - shaft_from_) / 2};
    b.albedo = 0.6;
    out.push_back(b);
  }
  SolidBox f;  // the flange
  f.pose = T_ * Eigen::Translation3d(0, 0, -off - 0.01);
  f.half = {0.025, 0.025, 0.008};
  f.albedo = 0.47;
  out.push_back(f);
}

}  // namespace softservo::sim
