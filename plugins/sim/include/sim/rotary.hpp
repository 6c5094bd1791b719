// sim/rotary.hpp — sim.rotary, a robot: the 1-DOF rotary stage holding a
// grasp; x = the stage angle (rad). It finds the world through
// Context::world (world_of()).
#pragma once

#include "sim/world.hpp"

#include <softservo/robot.hpp>
#include <softservo/workspace.hpp>

#include <vector>

namespace softservo::sim {

class SimRotary final : public softservo::Robot, public softservo::Workspace, public GraspDriver {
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
  // Its angle limits [min_deg, max_deg]: command() refuses a step beyond them.
  void workspace(softservo::VectorRef lo, softservo::VectorRef hi) const noexcept override {
    lo[0] = min_;
    hi[0] = max_;
  }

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

}  // namespace softservo::sim
