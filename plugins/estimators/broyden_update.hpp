// One step of the Broyden update rule, the paper's eq. (9):
//
//   Â(t) = Â(t−δt) + Γ (δη − Â(t−δt) δx) δxᵀ / (δxᵀ δx),   δx ≠ 0
//
// with the guards that keep one step bounded:
//
//   * no update when ‖δx‖ < min_step (the quotient is then rounding noise);
//   * each correction's Frobenius norm bounded by max_correction · ‖Â‖_F
//     (the "buckling" case: a small δx with a large δη would otherwise throw
//     Â far off in one step);
//   * an absolute bound: an update that would take ‖Â‖_F above max_norm is
//     not applied (max_norm = 0: no bound). The relative bound alone lets
//     ‖Â‖ grow by max_correction per cycle, geometrically.
//
// Whether an observation carries information at all under noise (the dead
// zone) is decided before, by the caller (online_estimator.hpp).
#pragma once

#include <softservo/types.hpp>

namespace softservo::estimators {

struct BroydenSettings {
  double gain = 0.01;           // Γ ∈ (0, 1]
  double min_step = 1e-9;       // ‖δx‖ threshold, units of x
  double max_correction = 0.1;  // max ‖ΔÂ‖_F / ‖Â‖_F per update
  double max_norm = 0.0;        // bound on ‖Â‖_F, η unit / x unit; 0 = none
};

enum class BroydenStep { Updated, Bounded, SkippedSmallStep, SkippedNonFinite, SkippedNormBound };

// [loop] Updates A in place; `innovation` is scratch of size m (no allocation).
BroydenStep broyden_update(Matrix& A, VectorCRef deta, VectorCRef dx, const BroydenSettings& s, Vector& innovation);

}  // namespace softservo::estimators
