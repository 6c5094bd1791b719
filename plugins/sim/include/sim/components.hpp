// sim/components.hpp — the sim.* components that live around sim.elastic:
//
//   sim.arm     robot      6-DOF TX-60 arm holding a grasp; x = chosen axes of its tool point (m)
//   sim.rotary  robot      1-DOF rotary stage holding a grasp; x = stage angle (rad)
//   sim.camera  camera     renders the world through its camera at the camera's fps
//   sim.truth   tracker    exact marker projections (+ optional noise), validity included
//   sim.oracle  estimator  exact Jacobian by finite differences: ∂s/∂x of point features, or
//                          (∂η/∂s)(∂s/∂x) for any features through the host's ∂η/∂s
//
// Each finds the world through Context::world (see world_of()).
#pragma once

#include "sim/kinematics.hpp"
#include "sim/world.hpp"

#include <softservo/camera.hpp>
#include <softservo/deferred_pixels.hpp>
#include <softservo/estimator.hpp>
#include <softservo/robot.hpp>
#include <softservo/tracker.hpp>

#include <array>
#include <exception>
#include <memory>
#include <optional>
#include <random>

namespace sim {

class SimArm final : public softservo::Robot, public GraspDriver {
 public:
  static std::vector<softservo::ParamSpec> params();
  explicit SimArm(const softservo::Context& ctx);
  ~SimArm() override;

  int dof() const override { return static_cast<int>(axes_.size()); }
  void start() override {}
  void read(softservo::VectorRef x) override;
  // Resolved-rate control: the commanded axes of the tool point follow u,
  // the other position axes and the orientation are held, through the
  // damped pseudo-inverse of the 6×6 Jacobian. Joint rates above the joint
  // speed limits are scaled down together; a step that would leave a joint
  // limit is refused (fault, arm held).
  softservo::Status command(softservo::VectorCRef u, double dt) override;
  softservo::Status stop() override;
  double max_velocity() const override { return max_speed_; }
  std::vector<std::string> log_columns() const override;
  void log_values(softservo::VectorRef out) const override;

  int grasp_index() const override { return grasp_; }
  int driver_dof() const override { return dof(); }
  Eigen::Isometry3d grasp_motion(const double* delta) const override;
  void add_gripper_boxes(std::vector<SolidBox>& out) const override;

  const Vector6d& joints() const { return q_; }
  const Vector6d& joint_rates() const { return qd_; }
  const ArmKinematics& kinematics() const { return kin_; }
  const Eigen::Isometry3d& tool_pose() const { return T_; }
  int saturations() const { return saturations_; }

 private:
  ElasticWorld& world_;
  ArmKinematics kin_;
  std::vector<int> axes_;
  int grasp_;
  double max_speed_, damping_, singular_eps_, hold_gain_;
  bool log_;
  Vector6d q_ = Vector6d::Zero(), qd_ = Vector6d::Zero();
  Eigen::Isometry3d T0_, T_;
  Eigen::Vector3d p_des_;
  Eigen::Matrix3d R_des_;
  double sigma_min_ = 0.0;
  double shaft_from_ = 0.0;
  int saturations_ = 0;
};

class SimRotary final : public softservo::Robot, public GraspDriver {
 public:
  static std::vector<softservo::ParamSpec> params();
  explicit SimRotary(const softservo::Context& ctx);
  ~SimRotary() override;

  int dof() const override { return 1; }
  void start() override {}
  void read(softservo::VectorRef x) override { x[0] = theta_; }
  softservo::Status command(softservo::VectorCRef u, double dt) override;
  softservo::Status stop() override { return softservo::Status::ok(); }
  double max_velocity() const override { return max_rate_; }

  int grasp_index() const override { return grasp_; }
  int driver_dof() const override { return 1; }
  Eigen::Isometry3d grasp_motion(const double* delta) const override;
  void add_gripper_boxes(std::vector<SolidBox>& out) const override;
  double angle() const { return theta_; }

 private:
  ElasticWorld& world_;
  int grasp_;
  Eigen::Vector3d axis_, center_, outward_;
  double theta0_, theta_, min_, max_, max_rate_;
};

class SimCamera final : public softservo::Camera, public softservo::DeferredPixels {
 public:
  static std::vector<softservo::ParamSpec> params();
  explicit SimCamera(const softservo::Context& ctx);
  void start() override;
  // Renders a new frame when a frame period has passed since the last one
  // (the first grab always renders), otherwise hands back the held frame.
  // Frames rotate through three buffers, so a consumer may keep the
  // previous frame's cv::Mat header across one grab. When the next grab
  // (one loop period on, as the last two grabs were apart) will render, the
  // renderer is told now (ElasticWorld::prepare_render). Deferred
  // (defer_pixels(true)), a new frame is drawn by the renderer's helper
  // thread from the scene as it is at the grab, while the caller steps the
  // world on: the same image, finished by finish_pixels() or the next grab.
  bool grab(double t, softservo::Frame& out) override;
  void defer_pixels(bool on) override;
  void finish_pixels() noexcept override;
  int width() const override { return world_.camera().config().width; }
  int height() const override { return world_.camera().config().height; }
  long frames_rendered() const { return rendered_; }

 private:
  ElasticWorld& world_;
  double period_;
  std::array<cv::Mat, 3> buf_;
  int current_ = -1;
  std::int64_t index_ = -1;
  double t_first_ = 0.0, t_frame_ = 0.0;
  double t_last_grab_ = -1.0;
  long rendered_ = 0;
  bool defer_ = false;
  std::exception_ptr failed_;  // of a deferred drawing, for the next grab
};

class SimTruth final : public softservo::Tracker, public softservo::PixelFree {
 public:
  static std::vector<softservo::ParamSpec> params();
  explicit SimTruth(const softservo::Context& ctx);
  void init(const softservo::Frame* first, const softservo::TrackContext& ctx, softservo::PointSet& s) override;
  void track(const softservo::Frame* frame, const softservo::TrackContext& ctx, softservo::PointSet& s) override;
  int point_count() const override { return world_.marker_count(); }

 private:
  ElasticWorld& world_;
  double noise_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

// Two modes, by whether `points` is given:
//   * points = [i, ...]: η is those markers' image positions (point
//     features), Â = ∂s/∂x of those markers — the original mode;
//   * no points: any features. Â = (∂η/∂s)(∂s/∂x), with ∂η/∂s the stacked
//     feature Jacobian the host hands every update (EstimatorInput::
//     feature_jacobian) and ∂s/∂x of the tracked points, tracked point j
//     being marker `markers[j]`; without `markers`, the marker whose
//     projection is nearest to tracked point j at the first update (so
//     sim.truth's order and any tracker's own both work; the tracker must
//     track one point per marker).
//     Until the first update brings ∂η/∂s, Â is a placeholder I and
//     exploring() holds the robot (u = 0), so no law ever uses it; an
//     ∂η/∂s whose 2k columns do not match the markers keeps it so (the run
//     times out instead of moving on a wrong Â; log column oracle_ok = 0).
class SimOracle final : public softservo::Estimator {
 public:
  static std::vector<softservo::ParamSpec> params();
  explicit SimOracle(const softservo::Context& ctx);
  void reset(softservo::VectorCRef eta0, softservo::VectorCRef x0) override;
  void update(const softservo::EstimatorInput& in) override;
  const softservo::Matrix& jacobian() const override { return A_; }
  bool exploring(softservo::VectorRef u) override;
  std::vector<std::string> log_columns() const override;
  void log_values(softservo::VectorRef out) const override;

  // Recomputes ∂s/∂x of the oracle's points from the world's current state
  // (also usable directly); in point mode that is A.
  bool evaluate();

 private:
  void project_points(Eigen::Ref<Eigen::VectorXd> s) const;
  // Â = F·∂s/∂x when F fits (feature mode); false otherwise.
  bool compose(softservo::MatrixCRef feature_jacobian);
  // points_[j] = the marker nearest to tracked point j in the image.
  void match_markers(softservo::VectorCRef s);

  ElasticWorld& world_;
  std::vector<int> points_;  // markers whose ∂s/∂x is computed, in s order
  bool feature_mode_ = false;
  bool composed_ = false;  // feature mode: Â came from a fitting ∂η/∂s
  bool match_by_image_ = false, match_pending_ = false;
  double step_;
  int every_;
  int task_dim_;
  int robot_dim_;  // n, the columns of Â
  long cycle_ = 0;
  std::unique_ptr<ElasticBody> probe_;  // the oracle's own copy: the world is never touched
  softservo::Matrix J_, J_keep_;        // ∂s/∂x of points_ (2·points × m)
  softservo::Matrix A_, A_next_;
  Eigen::VectorXd s_plus_, s_minus_;
  std::vector<double> delta_;
};

}  // namespace sim
