// The static law u = −λ J⁻¹ Δη (the paper's Remark 4 "traditional" design;
// J⁺, the damped least-squares pseudo-inverse, for an m × n J with m > n):
// no internal state (p = 0), energy H = ½‖Δη‖². ibvs uses it with J = Â,
// hirai_wada with J from its fixed lattice-and-camera model.
#pragma once

#include "controllers/velocity_limit.hpp"

#include <softservo/controller.hpp>
#include <softservo/linalg.hpp>

namespace softservo::controllers {

// [loop] Writes out.u (limited), out.p = 0, out.energy and out.near_singular.
// `effort` is caller-owned scratch of size m, so nothing allocates.
void static_law_update(double gain, MatrixCRef J, const ControlInput& in, ControlOutput& out, RobustSolver& solver,
                       Vector& effort, const VelocityLimit& limit);

}  // namespace softservo::controllers
