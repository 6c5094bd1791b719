// Conformance must fail this feature on `metadata` and `parameters` only: a
// sound feature (η = the point itself) exported with an empty description,
// a version that is not semantic and a parameter without a description or range.
#include "test_feature.hpp"

namespace {

struct GainSettings {
  double gain = 0.0;
  static const softservo::SettingsSpec<GainSettings>& spec() {
    static const auto spec = [] {
      softservo::SettingsSpec<GainSettings> s;
      s.field("gain", &GainSettings::gain).def(1.0);  // no doc, no range: the defect
      return s;
    }();
    return spec;
  }
};

}  // namespace

SOFTSERVO_PLUGIN(incomplete_metadata_plugin,
                 softservo::describe<softservo::testing::EchoFeature>("broken_metadata", "1", "", GainSettings::spec()))
