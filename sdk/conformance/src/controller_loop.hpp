// The closed loop the controller checks run a law in: the linear plant
// η̇ = A u + d(t) with an m × n A (m ≥ n), the target η* = 0.
#pragma once

#include "kit.hpp"
#include "softservo/controller.hpp"

#include <random>

namespace softservo::conformance::detail {

// The closed loops start this far from the target: ‖Δη(0)‖.
inline constexpr double kE0 = 10.0;
// Why the loop checks skip a law of trait model-based.
inline constexpr const char* kModelReason =
    "not applicable: model-based law (trait model-based) ignores Â, so an arbitrary plant is outside its model";

struct LoopRun {
  Vector initial_error, final_error;
  double max_error = 0.0, max_error_late = 0.0;  // ‖Δη‖ overall / in the second half
  double max_u = 0.0;                            // max_i |u_i|
  double max_h_increase = 0.0, h0 = 0.0;         // largest H(k+1) − H(k)
  double settle_time = -1.0;                     // first time ‖Δη‖ ≤ 1e-3 ‖Δη0‖ (and stays)
  bool finite = true;
};

// Runs the law on η̇ = A u + d(t) from Δη(0) = e0, with Â = Ahat (both
// m × n): reset(m), then `seconds` of cycles; |d_i| ≤ disturbance.
LoopRun simulate(Controller& law, const Matrix& A, const Matrix& Ahat, const Vector& e0, double seconds,
                 double disturbance);

// A random Δη of the given norm, R^m.
Vector random_error(int m, double norm, std::mt19937_64& rng);
// A random Δη of the given norm in range(A): one the robots can remove.
Vector reachable_error(const Matrix& A, double norm, std::mt19937_64& rng);

}  // namespace softservo::conformance::detail
