// Offline identification of b in η ≈ W(x) b (the paper's eqs. 5–8) from N
// samples (x(t_k), η(t_k)) of testing deformations. Reusable: the host's
// `softservo identify` collects the samples and calls fit_least_squares();
// tests call it directly.
//
// The long system W⃗ b = η⃗ (6)–(7) is solved by SVD, which gives exactly
// b̂ = (W⃗ᵀW⃗)⁻¹ W⃗ᵀ η⃗ (8) when W⃗ᵀW⃗ is invertible, without forming W⃗ᵀW⃗
// (which would square the condition number). When it is singular or nearly
// so (σ_min < rank_tolerance·σ_max: a coordinate that never moved, a degree
// the data cannot resolve) the Tikhonov solution [27]
//   b̂ = argmin ‖W⃗ b − η⃗‖² + λ²‖b‖²,  λ = regularisation · σ_max
// is returned instead, and the result says so.
#pragma once

#include "estimators/polynomial_regressor.hpp"

#include <softservo/types.hpp>

#include <vector>

namespace softservo::estimators {

struct FitOptions {
  double regularisation = 1e-6;   // λ / σ_max when Tikhonov is needed
  double rank_tolerance = 1e-10;  // σ_min / σ_max below which W⃗ᵀW⃗ counts as singular
};

struct FitResult {
  Vector b;                   // b̂, l entries
  int samples = 0;            // N
  bool regularised = false;   // Tikhonov was used
  double condition = 0.0;     // σ_max / σ_min of W⃗ (inf when rank deficient)
  double residual_rms = 0.0;  // √(mean over samples and coordinates of (η − W b̂)²)
};

// Collects samples; every x and η must have the regressor's m entries.
class IdentificationData {
 public:
  void add(VectorCRef x, VectorCRef eta) {
    xs_.emplace_back(x);
    etas_.emplace_back(eta);
  }
  std::size_t size() const { return xs_.size(); }
  const std::vector<Vector>& xs() const { return xs_; }
  const std::vector<Vector>& etas() const { return etas_; }

 private:
  std::vector<Vector> xs_, etas_;
};

// Throws softservo::Error when there are no samples, a sample has the wrong
// size, or a value is not finite.
FitResult fit_least_squares(const PolynomialRegressor& regressor, const IdentificationData& data,
                            const FitOptions& options = {});

}  // namespace softservo::estimators
