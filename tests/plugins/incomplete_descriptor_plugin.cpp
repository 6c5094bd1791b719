// A descriptor with a field left empty (no SDK version).
#include "test_feature.hpp"

extern "C" __attribute__((section(SOFTSERVO_DESCRIPTOR_SECTION), used, visibility("default")))
const softservo::PluginDescriptor softservo_plugin_descriptor = {"SOFTSERVO-PLUG1",
                                                                 SOFTSERVO_ABI_MAJOR,
                                                                 SOFTSERVO_API_MINOR,
                                                                 "",
                                                                 SOFTSERVO_COMPILER_ID,
                                                                 SOFTSERVO_EIGEN_VERSION_NUMBER,
                                                                 0,
                                                                 "incomplete_descriptor_plugin"};

extern "C" __attribute__((visibility("default"))) const softservo::ComponentList* softservo_plugin_components() {
  static const softservo::ComponentList list{
      softservo::describe<softservo::testing::EchoFeature>("test_incomplete", "1.0.0", "x", {})};
  return &list;
}
