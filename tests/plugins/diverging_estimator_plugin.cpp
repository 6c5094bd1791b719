// Conformance must fail this estimator on `converges` only: Broyden's rule
// with the sign of the correction flipped, so Â runs away from A — clamped
// to |Â_ij| ≤ 1e3 so it stays finite and no worse under noise than without.
#include <softservo/plugin.hpp>

#include <cmath>

namespace {

using namespace softservo;

class DivergingEstimator final : public Estimator {
 public:
  explicit DivergingEstimator(const Context& ctx)
      : A_(Matrix::Identity(ctx.task_dim, ctx.robot_coordinates())), innovation_(Vector::Zero(ctx.task_dim)) {
    if (ctx.task_dim < 1) throw ConfigError("", "needs the task dimension");
  }
  void reset(VectorCRef, VectorCRef) override { A_.setIdentity(); }
  void update(const EstimatorInput& in) override {
    if (!in.deta.allFinite() || !in.dx.allFinite()) return;
    const double n2 = in.dx.squaredNorm();
    if (!(n2 > 1e-18) || !std::isfinite(n2) || !std::isfinite(in.deta.norm() / std::sqrt(n2))) return;
    // No heap temporaries ([loop]): innovation = δη − Â δx, scaled in place.
    innovation_ = in.deta;
    innovation_.noalias() -= A_ * in.dx;
    innovation_ *= 0.05 / n2;
    A_.noalias() -= innovation_ * in.dx.transpose();  // the bug: −= instead of +=
    A_ = A_.cwiseMax(-1e3).cwiseMin(1e3);
    if (!A_.allFinite()) A_.setIdentity();
  }
  const Matrix& jacobian() const override { return A_; }

 private:
  Matrix A_;
  Vector innovation_;
};

}  // namespace

SOFTSERVO_PLUGIN(diverging_estimator_plugin,
                 softservo::describe<DivergingEstimator>("broken_diverging", "1.0.0",
                                                         "Broyden with the correction's sign flipped", {}))
