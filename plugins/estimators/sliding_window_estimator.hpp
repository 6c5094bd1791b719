// Estimator `sliding_window` — least squares over the last N informative
// observations, a Jacobian estimator beyond the paper. Each informative pair
// (past the noise-aware dead zone, online_estimator.hpp) is normalised by
// ‖δx_f‖ — φ = δx_f/‖δx_f‖, y = δη_f/‖δx_f‖, so every sample weighs the
// same — and kept in a ring of `window` samples. After each new sample
//
//   Â = argmin Σ_window ‖y_k − Â φ_k‖² + μ ‖Â − Â_prev‖²_F
//     = (Σ y φᵀ + μ Â_prev) (Σ φ φᵀ + μ I)⁻¹
//
// The small pull μ (`regularisation`) towards the previous estimate keeps
// the directions the window has not explored where they were (a plain least
// squares solution would be singular there) and costs a bias of μ / N.
// Unlike Broyden and RLS it forgets abruptly: a sample older than the window
// has no weight at all, so after a change of the plant (a stiffness step)
// Â is the new plant's once the window has turned over.
//
// The two m × m sums are kept incrementally and recomputed from the ring
// every `window` samples, against drift. Extra log column: window_fill
// (samples in the ring).
#pragma once

#include "estimators/online_estimator.hpp"

#include <Eigen/Cholesky>

#include <vector>

namespace softservo::estimators {

struct SlidingWindowOptions;  // its parameters (sliding_window_estimator.cpp)

class SlidingWindowEstimator final : public OnlineEstimator {
 public:
  explicit SlidingWindowEstimator(const Context& ctx);
  static std::vector<ParamSpec> params();

 private:
  SlidingWindowEstimator(const Context& ctx, const SlidingWindowOptions& options);
  // A secant over several cycles is one sample: memory counts samples.
  RuleStep correct(VectorCRef deta_f, VectorCRef dx_f, double max_norm, int cycles, double weight) override;
  void restart() override;
  void recompute_sums();
  std::vector<std::string> rule_log_columns() const override { return {"window_fill"}; }
  void rule_log_values(VectorRef out) const override { out(0) = count_; }

  int window_;
  double mu_;
  Matrix phis_, ys_;  // m × window rings of φ and y
  int count_ = 0, head_ = 0, since_recompute_ = 0;
  Matrix S_yphi_, S_phiphi_, M_, B_;
  Vector phi_, y_;
  Eigen::LLT<Matrix> llt_;
};

}  // namespace softservo::estimators
