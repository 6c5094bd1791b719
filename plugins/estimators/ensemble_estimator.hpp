// Estimator `ensemble` — runs several online estimators side by side on the
// same observations and hands the control law the Jacobian of the one that
// currently predicts the flow best, beyond the paper.
//
// Members are in-tree online estimators named in `members` (broyden, rls,
// sliding_window; a name may repeat only to no purpose: every member gets the
// same parameters). The ensemble declares the union of its members'
// parameters, and each member reads the ones it declares, so one [estimator]
// table configures them all (`gain` for broyden, `forgetting` for rls, ...).
//
// Selection: each member's prediction error ‖z − η̇‖ = ‖Â δx_f − δη_f‖/δt
// with its own Â before its update (the flow error, eq. 31) is averaged over
// `error_window` s (exponentially). The ensemble uses the member with the lowest
// average, switching only when another is better by the factor `switch_margin`
// (hysteresis: equal members do not make Â jump back and forth). It does not
// switch while the initialisation phase runs: the first member leads that
// phase (every member runs the same one, so with test motions all of them
// start the loop from the same Â(0)).
//
// Log columns: member (index into `members` of the one in use), error_<name>
// (each member's averaged prediction error, η units/s), then each member's
// own columns prefixed by its name.
#pragma once

#include "estimators/online_estimator.hpp"

#include <memory>
#include <string>
#include <vector>

namespace softservo::estimators {

class EnsembleEstimator final : public Estimator {
 public:
  explicit EnsembleEstimator(const Context& ctx);
  static std::vector<ParamSpec> params();

  void reset(VectorCRef eta0, VectorCRef x0) override;
  void update(const EstimatorInput& in) override;
  const Matrix& jacobian() const override { return members_[static_cast<std::size_t>(current_)]->jacobian(); }
  bool exploring(VectorRef u) override { return members_.front()->exploring(u); }
  std::vector<std::string> log_columns() const override;
  void log_values(VectorRef out) const override;

  int current() const { return current_; }
  double average_error(int member) const { return average_[static_cast<std::size_t>(member)]; }

 private:
  std::vector<std::string> names_;
  std::vector<std::unique_ptr<OnlineEstimator>> members_;
  std::vector<int> member_log_size_;
  std::vector<double> average_;
  double window_s_ = 0.0, margin_ = 0.0;
  int current_ = 0;
  bool primed_ = false;
  Vector scratch_u_;
};

}  // namespace softservo::estimators
