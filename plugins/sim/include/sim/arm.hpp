// sim/arm.hpp — sim.arm, a robot: the 6-DOF TX-60 arm holding a grasp;
// x = the chosen axes of its tool point (m). It finds the world through
// Context::world (world_of()).
#pragma once

#include "sim/kinematics.hpp"
#include "sim/world.hpp"

#include <softservo/robot.hpp>
#include <softservo/workspace.hpp>

#include <string>
#include <vector>

namespace softservo::sim {

class SimArm final : public softservo::Robot, public softservo::Workspace, public GraspDriver {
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
  // limit is refused (fault, arm held), and so is one that leaves the tool
  // more than max_lag (max_lag_deg) from where the commands put it: out of
  // reach, at a singularity, too fast for the joints.
  softservo::Status command(softservo::VectorCRef u, double dt) override;
  softservo::Status stop() override;
  double max_velocity() const override { return max_speed_; }
  // The box around the shoulder that holds every tool point the arm can
  // reach (its links' lengths plus the tool offset), on the exposed axes:
  // no command can take the tool outside it.
  void workspace(softservo::VectorRef lo, softservo::VectorRef hi) const noexcept override;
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
  // The tool point's distance from its commanded position (m), and its
  // orientation's from the held one (rad), after the last command.
  Eigen::Vector3d lag() const { return lag_; }
  double turn_lag() const { return turn_lag_; }

 private:
  ElasticWorld& world_;
  ArmKinematics kin_;
  std::vector<int> axes_;
  int grasp_;
  // [loop] The fault when the tool lags its command (`saturated`: this
  // step's joint rates were scaled down).
  softservo::Status check_lag(bool saturated);

  double max_speed_, damping_, singular_eps_, hold_gain_, max_lag_, max_lag_rad_;
  bool log_;
  Vector6d q_ = Vector6d::Zero(), qd_ = Vector6d::Zero();
  Eigen::Isometry3d T0_, T_;
  Eigen::Vector3d p_des_;
  Eigen::Matrix3d R_des_;
  Eigen::Vector3d reach_lo_, reach_hi_;  // workspace(), world frame
  double sigma_min_ = 0.0;
  Eigen::Vector3d lag_ = Eigen::Vector3d::Zero();
  double turn_lag_ = 0.0;
  double shaft_from_ = 0.0;
  int saturations_ = 0;
};

}  // namespace softservo::sim
