// Estimator `rls` — recursive least squares with exponential forgetting, a
// Jacobian estimator beyond the paper. Where Broyden (eq. 9) moves Â a fixed
// fraction Γ towards each new observation, RLS keeps a covariance P of the
// directions δx has explored and solves, at every informative observation,
//
//   Â = argmin Σ_k λ^(n−k) ‖y_k − Â φ_k‖²,   φ_k = δx_f / ‖δx_f‖, y_k = δη_f / ‖δx_f‖
//
// (the pair normalised by ‖δx_f‖, so P is dimensionless and every
// informative sample weighs the same):
//
//   k = P φ / (λ + φᵀ P φ),   Â ← Â + (y − Â φ) kᵀ,   P ← (P − k φᵀ P) / λ
//
// One P serves all m rows: they share the regressor φ. λ (`forgetting`)
// sets the memory, about 1/(1 − λ) informative samples.
//
// Under noise a secant below the dead zone (SNR weight w < 1) takes w of
// the full step and counts w of a sample (rls_estimator.cpp).
//
// Wind-up protection: with forgetting, a direction δx does not excite sees
// its P grow by 1/λ per sample without bound, and the next excitation throws
// Â far off. Three guards: the noise-aware dead zone skips uninformative
// samples entirely (no forgetting either, online_estimator.hpp); trace(P) is
// held at most m·`covariance` (P is scaled down); and P is kept symmetric.
// The absolute bound on ‖Â‖_F is honoured as for every online estimator.
//
// Extra log column: rls_trace (trace P / m).
#pragma once

#include "estimators/online_estimator.hpp"

#include <vector>

namespace softservo::estimators {

struct RlsOptions;  // its parameters (rls_estimator.cpp)

class RlsEstimator final : public OnlineEstimator {
 public:
  explicit RlsEstimator(const Context& ctx);
  static std::vector<ParamSpec> params();

  const Matrix& covariance() const { return P_; }

 private:
  RlsEstimator(const Context& ctx, const RlsOptions& options);
  // A secant over several cycles is one sample: memory counts samples.
  RuleStep correct(VectorCRef deta_f, VectorCRef dx_f, double max_norm, int cycles, double weight) override;
  void restart() override;
  std::vector<std::string> rule_log_columns() const override { return {"rls_trace"}; }
  void rule_log_values(VectorRef out) const override { out(0) = P_.trace() / m_; }

  double lambda_, p0_;
  Matrix P_;
  Vector phi_, y_, Pphi_, k_, e_, Ak_;
};

}  // namespace softservo::estimators
