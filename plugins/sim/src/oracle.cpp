// sim.oracle: the exact deformation Jacobian by finite differences of the simulated world.
#include "sim/oracle.hpp"

#include <softservo/error.hpp>
#include <softservo/settings.hpp>

#include <algorithm>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace softservo::sim {

using softservo::ConfigError;
using softservo::ParamSpec;
using softservo::SettingsSpec;

namespace {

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

}  // namespace softservo::sim
