// Conformance must fail this estimator on `recovers` only: a sound Broyden
// estimator whose input filter keeps a single NaN or Inf for ever, after
// which every update is skipped — Â stays finite but never learns again.
#include "test_broyden.hpp"

SOFTSERVO_PLUGIN(
    poisoned_estimator_plugin,
    softservo::describe<softservo::testing::TestBroyden<softservo::testing::BroydenDefect::PoisonableFilter>>(
        "broken_poisoned", "1.0.0", "Broyden whose input filter one NaN poisons for good", {}))
