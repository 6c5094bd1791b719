// Conformance must fail this feature on `metadata` and `parameters` only: a
// sound feature (η = the point itself) exported with an empty description,
// a version that is not semantic and a parameter without a description or range.
#include "test_feature.hpp"

SOFTSERVO_PLUGIN(incomplete_metadata_plugin,
                 softservo::describe<softservo::testing::EchoFeature>("broken_metadata", "1", "",
                                                                      {softservo::ParamSpec::number("gain").def(1.0)}))
