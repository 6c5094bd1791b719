#include "estimators/broyden_update.hpp"

#include <algorithm>
#include <cmath>

namespace softservo::estimators {

BroydenStep broyden_update(Matrix& A, VectorCRef deta, VectorCRef dx, const BroydenSettings& s, Vector& innovation) {
  if (!deta.allFinite() || !dx.allFinite()) return BroydenStep::SkippedNonFinite;
  const double dx2 = dx.squaredNorm();
  if (!(std::sqrt(dx2) >= s.min_step) || dx2 == 0.0) return BroydenStep::SkippedSmallStep;

  innovation.noalias() = deta - A * dx;
  // ‖innovation δxᵀ‖_F = ‖innovation‖ ‖δx‖
  double scale = s.gain / dx2;
  const double correction = scale * innovation.norm() * std::sqrt(dx2);
  const double norm_a = A.norm();
  const double bound = s.max_correction * std::max(norm_a, 1e-12);
  BroydenStep result = BroydenStep::Updated;
  if (correction > bound) {
    scale *= bound / correction;
    result = BroydenStep::Bounded;
  }
  if (s.max_norm > 0.0) {
    // ‖A + c i δxᵀ‖² = ‖A‖² + 2c iᵀ(A δx) + c² ‖i‖² ‖δx‖², with A δx = δη − i
    const double cross = innovation.dot(deta) - innovation.squaredNorm();
    const double after2 = norm_a * norm_a + 2.0 * scale * cross + scale * scale * innovation.squaredNorm() * dx2;
    if (after2 > s.max_norm * s.max_norm) return BroydenStep::SkippedNormBound;
  }
  A.noalias() += (scale * innovation) * dx.transpose();
  return result;
}

}  // namespace softservo::estimators
