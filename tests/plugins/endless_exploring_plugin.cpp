// Conformance must fail this estimator on `exploring-ends` only: a sound
// Broyden estimator whose initialisation phase never ends (the host has no
// bound of its own: phase 0 would run to the task's timeout).
#include "test_broyden.hpp"

SOFTSERVO_PLUGIN(
    endless_exploring_plugin,
    softservo::describe<softservo::testing::TestBroyden<softservo::testing::BroydenDefect::EndlessExploring>>(
        "broken_endless", "1.0.0", "Broyden whose exploring() never returns false", {}))
