// sim/oracle.hpp — sim.oracle, an estimator: the exact Jacobian by finite
// differences, ∂s/∂x of point features or (∂η/∂s)(∂s/∂x) for any features
// through the host's ∂η/∂s. It finds the world through Context::world
// (world_of()).
#pragma once

#include "sim/body.hpp"
#include "sim/world.hpp"

#include <softservo/estimator.hpp>

#include <memory>
#include <string>
#include <vector>

namespace softservo::sim {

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

}  // namespace softservo::sim
