// sim.rotary: the simulated 1-DOF rotary stage holding one end of the object.
#include "sim/rotary.hpp"

#include "settings_vectors.hpp"

#include <softservo/error.hpp>
#include <softservo/settings.hpp>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>

namespace softservo::sim {

using detail::kDeg;
using detail::vec3;
using softservo::ConfigError;
using softservo::Doubles;
using softservo::ParamSpec;
using softservo::SettingsSpec;
using softservo::Status;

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
  check_grasp_exists(world_, grasp_, "sim.rotary",
                     "; a two-robot setup needs grasps = [\"x-\", \"x+\"] and clamped = \"none\"");
  auto& body = world_.body();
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
  if (!u.allFinite()) return Status::fault("sim.rotary: refused a non-finite velocity command");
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

}  // namespace softservo::sim
