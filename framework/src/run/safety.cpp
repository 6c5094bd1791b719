#include "run/safety.hpp"

#include "run/pipeline.hpp"
#include "softservo/linalg.hpp"
#include "softservo/workspace.hpp"

#include <fmt/format.h>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>

namespace softservo::host {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// One value per coordinate from "one for all or one each" settings; `fill`
// when the setting is absent. The host has checked the count against m
// (config/per_coordinate_check.hpp); any other count is refused, never padded.
Vector per_coordinate(const char* key, const std::vector<double>& v, int m, double fill) {
  if (v.empty()) return Vector::Constant(m, fill);
  if (v.size() == 1) return Vector::Constant(m, v[0]);
  if (static_cast<int>(v.size()) != m)
    throw Error(fmt::format("[safety] {} has {} values; needs 1 or n = {}", key, v.size(), m));
  return Eigen::Map<const Vector>(v.data(), m);
}
}  // namespace

struct SafetyLayer::Svd {
  Eigen::JacobiSVD<Matrix> svd;
  // JacobiSVD::compute takes a const Matrix&: handed a Ref it would build a
  // temporary Matrix on the heap every cycle. Â is copied here instead.
  Matrix input;
};

SafetyLayer::SafetyLayer() : svd_(std::make_unique<Svd>()) {}
SafetyLayer::~SafetyLayer() = default;

bool declared_workspace(const Robot& robot, VectorRef lo, VectorRef hi) {
  const auto* w = dynamic_cast<const Workspace*>(&robot);
  if (!w) return false;
  lo.setConstant(-kInf);
  hi.setConstant(kInf);
  w->workspace(lo, hi);
  return true;
}

std::string format_vector(VectorCRef v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += fmt::format("{}{:.6g}", i ? ", " : "", v(i));
  return s + "]";
}

void SafetyLayer::configure(const SafetySettings& s, int m, int n, const std::vector<RobotSlot>& robots, double dt) {
  vmax_ = per_coordinate("max_velocity", s.max_velocity, n, kInf);
  for (const auto& r : robots) {
    const double rv = r.robot->max_velocity();
    for (int j = 0; j < r.dof; ++j) vmax_(r.offset + j) = std::min(vmax_(r.offset + j), rv);
  }
  amax_ = per_coordinate("max_acceleration", s.max_acceleration, n, kInf);
  box_min_ = per_coordinate("box_min", s.box_min, n, -kInf);
  box_max_ = per_coordinate("box_max", s.box_max, n, kInf);
  // The box is also what each robot declares of its own workspace
  // (softservo/workspace.hpp): the pipeline's box can narrow it, never widen it.
  for (const auto& r : robots) {
    Vector lo(r.dof), hi(r.dof);
    if (!declared_workspace(*r.robot, lo, hi)) continue;
    for (int j = 0; j < r.dof; ++j) {
      box_min_(r.offset + j) = std::max(box_min_(r.offset + j), lo(j));
      box_max_(r.offset + j) = std::min(box_max_(r.offset + j), hi(j));
    }
  }
  last_u_ = Vector::Zero(n);
  dt_ = dt;
  max_condition_ = s.max_condition;
  // cond(Â) of an m × n Â: σ_max/σ_min over its n singular values.
  svd_->svd = Eigen::JacobiSVD<Matrix>(m, n);
  svd_->input = Matrix::Zero(m, n);
}

Status SafetyLayer::check_finite(const char* name, VectorCRef v) const {
  if (v.allFinite()) return Status::ok();
  return Status::fault(fmt::format("non-finite {}, {} = {}", name, name, format_vector(v)));
}

Status SafetyLayer::check_points(const PointSet& s) const {
  for (int i = 0; i < s.size(); ++i) {
    if (!s.valid[static_cast<std::size_t>(i)]) continue;
    const double u = s.uv(2 * i), v = s.uv(2 * i + 1);
    if (!std::isfinite(u) || !std::isfinite(v))
      return Status::fault(fmt::format("non-finite s, point {} = [{:.6g}, {:.6g}] flagged valid", i, u, v));
  }
  return Status::ok();
}

Status SafetyLayer::check_position(VectorCRef x) const {
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (x(i) < box_min_(i))
      return Status::fault(fmt::format("task-space box, x{} = {:.6g} < box_min {:.6g}", i, x(i), box_min_(i)));
    if (x(i) > box_max_(i))
      return Status::fault(fmt::format("task-space box, x{} = {:.6g} > box_max {:.6g}", i, x(i), box_max_(i)));
  }
  return Status::ok();
}

Status SafetyLayer::limit_command(VectorRef u, bool& limited) {
  limited = false;
  if (!u.allFinite()) return Status::fault("non-finite u, u = " + format_vector(u));
  if (scale_into_limits(u, vmax_) < 1.0) limited = true;
  // The ramp: Δu scaled down uniformly until every |Δu_i| <= amax_i·δt.
  double ramp = 1.0;
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    const double du = std::abs(u(i) - last_u_(i)), allowed = amax_(i) * dt_;
    if (du > allowed) ramp = std::min(ramp, allowed / du);
  }
  if (ramp < 1.0) {
    for (Eigen::Index i = 0; i < u.size(); ++i) {
      const double allowed = amax_(i) * dt_;
      double v = last_u_(i) + ramp * (u(i) - last_u_(i));
      // Rounding can leave the computed |v − u_prev| an ulp above the allowed
      // step. That ulp is at the scale of the larger of |v| and |u_prev|, so
      // step v towards u_prev by that much until the check, as computed,
      // holds (one or two steps); failing that, hold the last command.
      for (int k = 0; k < 8 && std::abs(v - last_u_(i)) > allowed; ++k) {
        const double scale = std::max(std::abs(v), std::abs(last_u_(i)));
        const double ulp = std::nextafter(scale, kInf) - scale;
        v += v > last_u_(i) ? -ulp : ulp;
      }
      if (std::abs(v - last_u_(i)) > allowed) v = last_u_(i);
      u(i) = v;
    }
    // u_prev was sent, so it is inside the velocity limits and so are the
    // points between it and u — up to rounding, which this clamps away.
    for (Eigen::Index i = 0; i < u.size(); ++i) u(i) = std::clamp(u(i), -vmax_(i), vmax_(i));
    limited = true;
  }
  return Status::ok();
}

Status SafetyLayer::limit_command(VectorRef u, VectorCRef x, bool& limited) {
  Status st = limit_command(u, limited);
  if (!st) return st;
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    const double next = x(i) + u(i) * dt_;
    if (next < box_min_(i) || next > box_max_(i))
      return Status::fault(
          fmt::format("task-space box, x{} + u{}·δt = {:.6g} + {:.6g}·{:g} = {:.6g} outside [{:.6g}, {:.6g}]", i, i,
                      x(i), u(i), dt_, next, box_min_(i), box_max_(i)));
  }
  return Status::ok();
}

Status SafetyLayer::check_jacobian(MatrixCRef A) {
  if (!A.allFinite()) {
    std::string values;
    for (Eigen::Index i = 0; i < A.rows(); ++i) values += (i ? ", " : "") + format_vector(A.row(i).transpose());
    return Status::fault("non-finite A, A = [" + values + "]");
  }
  svd_->input = A;
  svd_->svd.compute(svd_->input);
  const auto& s = svd_->svd.singularValues();
  const double smin = s(s.size() - 1);
  last_condition_ = smin > 0 ? s(0) / smin : std::numeric_limits<double>::infinity();
  if (last_condition_ > max_condition_)
    return Status::fault(
        fmt::format("ill-conditioned Jacobian estimate, cond(Â) = {:.3g} > {:.3g}", last_condition_, max_condition_));
  return Status::ok();
}

}  // namespace softservo::host
