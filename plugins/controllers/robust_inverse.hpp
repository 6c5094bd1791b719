// u = Â⁻¹ y for every law, through RobustSolver (LU where Â is provably well
// conditioned, else SVD damped below σ_max/max_condition), plus two guards
// the relative damping cannot give:
//   * a Â whose entries are all below 1e-150 is treated as zero (u = 0):
//     there σ² underflows, so the Tikhonov factor σ/(σ² + λ²) is no longer
//     computed correctly, and a "valid" inverse of such a Â (1e-300·I say)
//     would command ~1e300 — finite, but no robot command;
//   * a non-finite result is replaced by u = 0.
// Returns true when u is not a plain inverse (damped, zeroed): the cycle's
// near_singular flag.
#pragma once

#include <softservo/linalg.hpp>

namespace softservo::controllers {

// [loop] No allocation.
bool robust_inverse(RobustSolver& solver, MatrixCRef A, VectorCRef y, VectorRef u);

}  // namespace softservo::controllers
