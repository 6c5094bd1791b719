// sim/components.hpp — the sim.* components that live around sim.elastic:
//
//   sim.arm     robot      6-DOF TX-60 arm holding a grasp; x = chosen axes of its tool point (m)
//   sim.rotary  robot      1-DOF rotary stage holding a grasp; x = stage angle (rad)
//   sim.camera  camera     renders the world through its camera at the camera's fps
//   sim.truth   tracker    exact marker projections (+ optional noise), validity included
//   sim.oracle  estimator  exact Jacobian by finite differences: ∂s/∂x of point features, or
//                          (∂η/∂s)(∂s/∂x) for any features through the host's ∂η/∂s
//
// Each finds the world through Context::world (see world_of()) and has
// its own header (sim/arm.hpp, ...); this one includes them all.
#pragma once

#include "sim/arm.hpp"
#include "sim/camera.hpp"
#include "sim/oracle.hpp"
#include "sim/rotary.hpp"
#include "sim/truth.hpp"
