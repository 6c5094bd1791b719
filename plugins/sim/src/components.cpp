// sim.arm, sim.rotary, sim.camera, sim.truth, sim.oracle.
#include "sim/components.hpp"

#include <softservo/error.hpp>
#include <softservo/settings.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

namespace sim {

using softservo::ConfigError;
using softservo::Doubles;
using softservo::ParamSpec;
using softservo::SettingsSpec;
using softservo::Status;

namespace {
constexpr double kDeg = M_PI / 180.0;

softservo::Doubles to_doubles(const Vector6d& v, double scale) {
  softservo::Doubles d;
  for (int i = 0; i < 6; ++i) d.push_back(v[i] * scale);
  return d;
}

Vector6d vec6(const softservo::Doubles& v, const std::string& key, double scale) {
  if (v.size() != 6) throw ConfigError(key, key + " must have 6 elements");
  Vector6d out;
  for (int i = 0; i < 6; ++i) out[i] = v[i] * scale;
  return out;
}

Eigen::Vector3d vec3(const softservo::Doubles& v, const std::string& key) {
  if (v.size() != 3) throw ConfigError(key, key + " must have 3 elements");
  return {v[0], v[1], v[2]};
}

bool finite(softservo::VectorCRef u) { return u.allFinite(); }
}  // namespace

// ---------------------------------------------------------------- sim.arm

namespace {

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
      s.field("log", &S::log).def(false).doc("add per-cycle log columns: joint angles (rad), smallest singular value");
      // Its old name; `damping` is a control law's C everywhere else.
      s.alias("damping", "ik_damping");
      return s;
    }();
    return spec;
  }
};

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
  log_ = conf.log;

  auto& body = world_.body();
  if (grasp_ >= body.grasp_count())
    throw ConfigError("grasp", "sim.arm: grasp " + std::to_string(grasp_) +
                                   " does not exist (world.object.grasps has " + std::to_string(body.grasp_count()) +
                                   ")");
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
  p_des_ = T_.translation();
  R_des_ = T_.linear();
  world_.attach(this);
}

SimArm::~SimArm() { world_.detach(this); }

void SimArm::read(softservo::VectorRef x) {
  for (std::size_t i = 0; i < axes_.size(); ++i) x[static_cast<Eigen::Index>(i)] = T_.translation()[axes_[i]];
}

Status SimArm::command(softservo::VectorCRef u, double dt) {
  if (u.size() != dof()) return Status::fault("sim.arm: command has the wrong size");
  if (!finite(u)) {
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
  return Status::ok();
}

Status SimArm::stop() {
  qd_.setZero();
  p_des_ = T_.translation();
  R_des_ = T_.linear();
  return Status::ok();
}

std::vector<std::string> SimArm::log_columns() const {
  if (!log_) return {};
  return {"arm_q1", "arm_q2", "arm_q3", "arm_q4", "arm_q5", "arm_q6", "arm_sigma_min"};
}

void SimArm::log_values(softservo::VectorRef out) const {
  if (!log_) return;
  out.head<6>() = q_;
  out[6] = sigma_min_;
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

// ---------------------------------------------------------------- sim.rotary

namespace {

struct RotarySettings {
  int grasp;
  Doubles rotation_axis;
  std::optional<Doubles> axis_point;
  double angle0_deg;
  double min_deg;
  double max_deg;
  double max_velocity;

  static const SettingsSpec<RotarySettings>& spec() {
    using S = RotarySettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.field("grasp", &S::grasp)
          .def(std::int64_t{1})
          .range(-1, 63)
          .doc("index into world.object.grasps of the region the stage holds (-1: none)");
      s.field("rotation_axis", &S::rotation_axis)
          .def(Doubles{1, 0, 0})
          .size(3)
          .doc("rotation axis (world), any length");
      s.field("axis_point", &S::axis_point)
          .size(3)
          .unit("m")
          .doc("a point on the axis (default: the centre of the held region)");
      s.field("angle0_deg", &S::angle0_deg).def(0.0).range(-360, 360).unit("deg").doc("stage angle at start");
      s.field("min_deg", &S::min_deg).def(-90.0).range(-360, 360).unit("deg").doc("lower angle limit");
      s.field("max_deg", &S::max_deg).def(90.0).range(-360, 360).unit("deg").doc("upper angle limit");
      s.field("max_velocity", &S::max_velocity)
          .def(1.0)
          .above(0)
          .unit("rad/s")
          .doc("speed limit; faster commands are clipped to it");
      // Their old names: `axis` is an image coordinate of the distance
      // feature, `center` a pixel (the camera roll's pivot).
      s.alias("axis", "rotation_axis");
      s.alias("center", "axis_point");
      return s;
    }();
    return spec;
  }
};

}  // namespace

std::vector<ParamSpec> SimRotary::params() { return RotarySettings::spec().params(); }

SimRotary::SimRotary(const softservo::Context& ctx) : world_(world_of(ctx, "sim.rotary")) {
  const auto conf = ctx.params.as<RotarySettings>();
  grasp_ = conf.grasp;
  auto& body = world_.body();
  if (grasp_ >= body.grasp_count())
    throw ConfigError("grasp", "sim.rotary: grasp " + std::to_string(grasp_) +
                                   " does not exist (world.object.grasps has " + std::to_string(body.grasp_count()) +
                                   "; a two-robot setup needs grasps = [\"x-\", \"x+\"] and clamped = \"none\")");
  axis_ = vec3(conf.rotation_axis, "rotation_axis");
  if (axis_.norm() < 1e-12) throw ConfigError("rotation_axis", "sim.rotary: rotation_axis must not be zero");
  axis_.normalize();
  center_ = conf.axis_point ? vec3(*conf.axis_point, "axis_point")
                            : (grasp_ >= 0 ? body.grasp_center(grasp_) : body.config().origin + body.config().size / 2);
  outward_ = Eigen::Vector3d::Zero();
  if (grasp_ >= 0) {
    outward_ = body.config().grasps[grasp_].outward();
  }
  theta0_ = theta_ = conf.angle0_deg * kDeg;
  min_ = conf.min_deg * kDeg;
  max_ = conf.max_deg * kDeg;
  if (!(min_ <= theta_ && theta_ <= max_))
    throw ConfigError("angle0_deg", "sim.rotary: angle0_deg is outside [min_deg, max_deg]");
  max_rate_ = conf.max_velocity;
  world_.attach(this);
}

SimRotary::~SimRotary() { world_.detach(this); }

Status SimRotary::command(softservo::VectorCRef u, double dt) {
  if (u.size() != 1) return Status::fault("sim.rotary: command has the wrong size");
  if (!finite(u)) return Status::fault("sim.rotary: refused a non-finite velocity command");
  if (!(dt > 0)) return Status::fault("sim.rotary: non-positive period");
  const double w = std::clamp(u[0], -max_rate_, max_rate_);
  const double next = theta_ + w * dt;
  if (next < min_ || next > max_) {
    char buf[128];
    std::snprintf(buf, sizeof buf,
                  "sim.rotary: refused: the stage would leave its limits (%.2f deg, allowed [%.2f, %.2f])", next / kDeg,
                  min_ / kDeg, max_ / kDeg);
    return Status::fault(buf);
  }
  theta_ = next;
  return Status::ok();
}

Eigen::Isometry3d SimRotary::grasp_motion(const double* delta) const {
  const double a = theta_ - theta0_ + (delta ? delta[0] : 0.0);
  return Eigen::Translation3d(center_) * Eigen::AngleAxisd(a, axis_) * Eigen::Translation3d(-center_);
}

void SimRotary::add_gripper_boxes(std::vector<SolidBox>& out) const {
  if (grasp_ < 0) return;
  SolidBox b;
  const auto& box = world_.body().grasp_box(grasp_);
  const Eigen::Vector3d face_c = box.center() + outward_.cwiseProduct(box.sizes()) / 2;
  b.pose = grasp_motion(nullptr) * Eigen::Translation3d(face_c + outward_ * 0.03);
  b.half = Eigen::Vector3d::Constant(0.026);
  b.half += outward_.cwiseAbs() * (0.025 - 0.026);
  b.albedo = 0.47;
  out.push_back(b);
}

// ---------------------------------------------------------------- sim.camera

std::vector<ParamSpec> SimCamera::params() { return {}; }

SimCamera::SimCamera(const softservo::Context& ctx) : world_(world_of(ctx, "sim.camera")) {
  period_ = 1.0 / world_.camera().config().fps;
}

void SimCamera::start() {}

bool SimCamera::grab(double t, softservo::Frame& out) {
  if (failed_) std::rethrow_exception(std::exchange(failed_, nullptr));
  const bool first = index_ < 0;
  if (first) t_first_ = t;
  if (first || t >= t_first_ + (index_ + 1) * period_ - 1e-9) {
    current_ = (current_ + 1) % 3;
    if (defer_)
      world_.start_render(buf_[static_cast<std::size_t>(current_)]);
    else
      world_.render(buf_[static_cast<std::size_t>(current_)]);
    ++index_;
    ++rendered_;
    t_frame_ = t;
  }
  // (Deferred, the helper is woken by the frame itself, which nobody waits for at once.)
  if (const double dt = t - t_last_grab_;
      !defer_ && t_last_grab_ >= 0 && dt > 0 && t + dt >= t_first_ + (index_ + 1) * period_ - 1e-9)
    world_.prepare_render();
  t_last_grab_ = t;
  out.image = buf_[static_cast<std::size_t>(current_)];
  out.t = t_frame_;
  out.index = index_;
  return true;
}

void SimCamera::defer_pixels(bool on) {
  if (!on) finish_pixels();
  defer_ = on;
}

void SimCamera::finish_pixels() noexcept {
  try {
    world_.finish_render();
  } catch (...) {
    failed_ = std::current_exception();
  }
}

// ---------------------------------------------------------------- sim.truth

namespace {

struct TruthSettings {
  double extra_noise_px;
  static const SettingsSpec<TruthSettings>& spec() {
    static const auto spec = [] {
      SettingsSpec<TruthSettings> s;
      s.field("extra_noise_px", &TruthSettings::extra_noise_px)
          .def(0.0)
          .range(0, 50)
          .unit("px")
          .doc("Gaussian noise added on top of world.camera.noise_px");
      return s;
    }();
    return spec;
  }
};

struct OracleSettings {
  std::optional<std::vector<int>> points;
  std::optional<std::vector<int>> markers;
  double step;
  int every;
  static const SettingsSpec<OracleSettings>& spec() {
    using S = OracleSettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.field("points", &S::points)
          .at_least(0)
          .doc(
              "marker indices whose image positions are η (point features), in η order: m = 2 × count; "
              "absent = any features: Â = (∂η/∂s)(∂s/∂x) with the host's ∂η/∂s");
      s.field("markers", &S::markers)
          .at_least(0)
          .doc(
              "without points: the marker each tracked point is, in tracker order (default: tracked "
              "point j = marker j, as sim.truth tracks)");
      s.field("step", &S::step)
          .def(1e-4)
          .range_open_closed(0, 0.01)
          .doc("central finite-difference step in each robot coordinate (m or rad)");
      s.field("every", &S::every).def(std::int64_t{1}).range(1, 100000).doc("recompute the Jacobian every N cycles");
      return s;
    }();
    return spec;
  }
};

}  // namespace

std::vector<ParamSpec> SimTruth::params() { return TruthSettings::spec().params(); }

SimTruth::SimTruth(const softservo::Context& ctx)
    : world_(world_of(ctx, "sim.truth")), rng_(ctx.seed * 0x2545F4914F6CDD1Dull + 0x7275746873ull) {
  const double a = world_.camera().config().noise_px, b = ctx.params.as<TruthSettings>().extra_noise_px;
  noise_ = std::sqrt(a * a + b * b);
}

void SimTruth::init(const softservo::Frame* frame, const softservo::TrackContext& ctx, softservo::PointSet& s) {
  s.resize(world_.marker_count());
  track(frame, ctx, s);
}

void SimTruth::track(const softservo::Frame*, const softservo::TrackContext&, softservo::PointSet& s) {
  if (s.size() != world_.marker_count()) s.resize(world_.marker_count());  // init() was skipped
  world_.project_markers(s.uv, s.valid);
  if (noise_ > 0)
    for (Eigen::Index i = 0; i < s.uv.size(); ++i) s.uv[i] += noise_ * normal_(rng_);
}

// ---------------------------------------------------------------- sim.oracle

std::vector<ParamSpec> SimOracle::params() { return OracleSettings::spec().params(); }

SimOracle::SimOracle(const softservo::Context& ctx)
    : world_(world_of(ctx, "sim.oracle")), task_dim_(ctx.task_dim), robot_dim_(ctx.robot_coordinates()) {
  const auto conf = ctx.params.as<OracleSettings>();
  feature_mode_ = !conf.points.has_value();
  if (!feature_mode_ && conf.markers)
    throw ConfigError("markers",
                      "sim.oracle: markers maps tracked points for feature mode; with points given "
                      "η is those markers already");
  std::vector<int> chosen;
  if (!feature_mode_)
    chosen = *conf.points;
  else if (conf.markers)
    chosen = *conf.markers;
  else
    for (int i = 0; i < world_.marker_count(); ++i) chosen.push_back(i);
  // Without `markers`, which marker each tracked point is comes from the
  // image: the nearest projected marker at the first update (a tracker such
  // as lucas_kanade numbers the dots it finds in its own order).
  match_by_image_ = feature_mode_ && !conf.markers;
  const std::string key = feature_mode_ ? "markers" : "points";
  for (int i : chosen) {
    if (i < 0 || i >= world_.marker_count())
      throw ConfigError(key, "sim.oracle: marker " + std::to_string(i) + " does not exist (the world has " +
                                 std::to_string(world_.marker_count()) + ")");
    points_.push_back(i);
  }
  step_ = conf.step;
  every_ = conf.every;
  const int rows = 2 * static_cast<int>(points_.size());
  if (!feature_mode_ && task_dim_ > 0 && task_dim_ != rows)
    throw ConfigError("points", "sim.oracle: " + std::to_string(points_.size()) + " points give 2×" +
                                    std::to_string(points_.size()) + " = " + std::to_string(rows) +
                                    " rows, but the task dimension is " + std::to_string(task_dim_) +
                                    " (leave points out for other features)");
  if (feature_mode_ && task_dim_ <= 0)
    throw ConfigError("points", "sim.oracle without points needs the task dimension m > 0");
  const int m = feature_mode_ ? task_dim_ : rows;
  // ∂s/∂x has one column per robot coordinate: n of them (m where the host
  // did not say, as before API minor 9).
  const int n = robot_dim_ > 0 ? robot_dim_ : m;
  probe_ = std::make_unique<ElasticBody>(world_.body().config());
  J_.setZero(rows, n);
  J_keep_.setZero(rows, n);
  A_.setZero(m, n);
  A_next_.setZero(m, n);
  s_plus_.setZero(rows);
  s_minus_.setZero(rows);
}

void SimOracle::project_points(Eigen::Ref<Eigen::VectorXd> s) const {
  for (std::size_t i = 0; i < points_.size(); ++i) {
    Eigen::Vector2d uv;
    world_.camera().project(probe_->marker_position(points_[i]), uv);
    s.segment<2>(2 * static_cast<Eigen::Index>(i)) = uv;
  }
}

bool SimOracle::evaluate() {
  const int n = static_cast<int>(J_.cols());
  if (probe_->config().young_modulus != world_.body().config().young_modulus)  // a stiffness fault
    probe_->set_young_modulus(world_.body().config().young_modulus);
  bool ok = true;
  int col = 0;
  for (auto* d : world_.drivers()) {
    for (int j = 0; j < d->driver_dof(); ++j, ++col) {
      if (col >= n) return false;
      for (int sign = 0; sign < 2; ++sign) {
        probe_->copy_state_from(world_.body());
        std::fill(delta_.begin(), delta_.end(), 0.0);
        delta_[static_cast<std::size_t>(j)] = sign == 0 ? step_ : -step_;
        if (d->grasp_index() >= 0) probe_->set_grasp_motion(d->grasp_index(), d->grasp_motion(delta_.data()));
        ok = probe_->solve().converged && ok;
        project_points(sign == 0 ? s_plus_ : s_minus_);
      }
      J_.col(col) = (s_plus_ - s_minus_) / (2 * step_);
    }
  }
  if (!feature_mode_) A_ = J_;  // same size: no allocation
  return ok && col == n;
}

void SimOracle::match_markers(softservo::VectorCRef s) {
  // points_ has one entry per tracked point already: remapped in place.
  for (std::size_t j = 0; j < points_.size(); ++j) {
    const Eigen::Vector2d sj = s.segment<2>(2 * static_cast<Eigen::Index>(j));
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < world_.marker_count(); ++i) {
      Eigen::Vector2d uv;
      if (!world_.camera().project(world_.body().marker_position(i), uv)) continue;
      if (const double d = (uv - sj).squaredNorm(); d < best) {
        best = d;
        points_[j] = i;
      }
    }
  }
  match_pending_ = false;
}

bool SimOracle::compose(softservo::MatrixCRef F) {
  if (F.rows() != A_.rows() || F.cols() != J_.rows()) return false;
  A_next_.noalias() = F * J_;  // preallocated: no allocation
  if (!A_next_.allFinite()) return false;
  A_ = A_next_;
  return true;
}

void SimOracle::reset(softservo::VectorCRef, softservo::VectorCRef) {
  const int n = static_cast<int>(J_.cols());
  if (world_.total_dof() != n)
    throw softservo::Error("sim.oracle: the robots have " + std::to_string(world_.total_dof()) +
                           " coordinates but the task has n = " + std::to_string(n));
  std::size_t maxdof = 1;
  for (auto* d : world_.drivers()) maxdof = std::max(maxdof, static_cast<std::size_t>(d->driver_dof()));
  delta_.assign(maxdof, 0.0);
  cycle_ = 0;
  composed_ = false;
  match_pending_ = match_by_image_;
  if (feature_mode_) A_.setIdentity();  // the placeholder until ∂η/∂s arrives (exploring() holds the robot)
  if (!evaluate()) throw softservo::Error("sim.oracle: the finite-difference solves did not converge");
}

void SimOracle::update(const softservo::EstimatorInput& in) {
  if (++cycle_ % every_ == 0) {
    J_keep_ = J_;  // same size: no allocation
    if (!evaluate() || !J_.allFinite()) {
      J_ = J_keep_;
      if (!feature_mode_) A_ = J_;
    }
  }
  if (feature_mode_) {
    if (match_pending_ && in.s.size() == J_.rows()) {
      J_keep_ = J_;
      match_markers(in.s);
      if (!evaluate() || !J_.allFinite()) J_ = J_keep_;
    }
    // A ∂η/∂s that does not fit (or a non-finite product) keeps the last Â.
    if (compose(in.feature_jacobian)) composed_ = true;
  }
}

bool SimOracle::exploring(softservo::VectorRef u) {
  if (!feature_mode_ || composed_) return false;
  u.setZero();
  return true;
}

std::vector<std::string> SimOracle::log_columns() const {
  if (!feature_mode_) return {};
  return {"oracle_ok"};
}

void SimOracle::log_values(softservo::VectorRef out) const {
  if (feature_mode_) out(0) = composed_ ? 1.0 : 0.0;
}

}  // namespace sim
