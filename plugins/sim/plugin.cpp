// The softservo_sim plugin library: the simulated world and its components.
#include "sim/components.hpp"
#include "sim/outline_truth.hpp"
#include "sim/world.hpp"

#include <softservo/plugin.hpp>

SOFTSERVO_PLUGIN(
    softservo_sim,
    softservo::describe<softservo::sim::ElasticWorld>(
        "sim.elastic", "1.0.0", "simulated scene: neo-Hookean FEM block (quasi-static Newton), grasps, markers, camera",
        softservo::sim::ElasticWorld::params(), {"simulator"}),
    softservo::describe<softservo::sim::SimArm>(
        "sim.arm", "1.0.0", "simulated 6-DOF Staubli TX-60 arm, resolved-rate control of its tool point",
        softservo::sim::SimArm::params(), {"needs-world"}),
    softservo::describe<softservo::sim::SimRotary>("sim.rotary", "1.0.0",
                                                   "simulated 1-DOF rotary stage holding one end of the object",
                                                   softservo::sim::SimRotary::params(), {"needs-world"}),
    softservo::describe<softservo::sim::SimCamera>("sim.camera", "1.0.0",
                                                   "renders the simulated world (textured, z-buffered, 8-bit)",
                                                   softservo::sim::SimCamera::params(), {"needs-world"}),
    softservo::describe<softservo::sim::SimTruth>("sim.truth", "1.0.0",
                                                  "ground-truth tracker: exact marker projections of the sim world",
                                                  softservo::sim::SimTruth::params(), {"needs-world"}),
    softservo::describe<softservo::sim::SimOutline>(
        "sim.outline", "1.0.0",
        "ground-truth outline: N points of the body's exact silhouette (or its centre line), ordered as contour",
        softservo::sim::SimOutline::params(), {"needs-world", "outline"}),
    softservo::describe<softservo::sim::SimOracle>(
        "sim.oracle", "1.0.0", "exact deformation Jacobian of point features by finite differences of the sim world",
        softservo::sim::SimOracle::params(), {"needs-world"}))
