// One step of the Broyden update rule, the paper's eq. (9):
//
//   Â(t) = Â(t−δt) + Γ (δη − Â(t−δt) δx) δxᵀ / (δxᵀ δx),   δx ≠ 0
//
// with the two guards of docs/architecture.md §7: no update when ‖δx‖ < min_step (the
// quotient is then dominated by noise), and the correction's Frobenius norm
// bounded by max_correction · ‖Â‖_F (the "buckling" case: a small δx with a
// large δη would otherwise throw Â far off in one step).
#pragma once

#include <softservo/types.hpp>

namespace softservo::estimators {

struct BroydenSettings {
  double gain = 0.01;            // Γ ∈ (0, 1]
  double min_step = 1e-9;        // ‖δx‖ threshold, units of x
  double max_correction = 0.1;   // max ‖ΔÂ‖_F / ‖Â‖_F per update
};

enum class BroydenStep { Updated, Bounded, SkippedSmallStep, SkippedNonFinite };

// [loop] Updates A in place; `innovation` is scratch of size m (no allocation).
BroydenStep broyden_update(Matrix& A, VectorCRef deta, VectorCRef dx, const BroydenSettings& s,
                           Vector& innovation);

}  // namespace softservo::estimators
