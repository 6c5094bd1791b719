// A library with a sound feature and a component whose kind is a number no
// row of softservo/kinds.hpp has (a corrupt list, or a newer SDK's kind):
// the host skips that one with a reason and keeps the other, and
// conformance fails it on `metadata`.
#include "test_feature.hpp"

namespace {

softservo::ComponentInfo of_unknown_kind() {
  auto info = softservo::describe<softservo::testing::EchoFeature>("test_unknown_kind", "1.0.0",
                                                                   "a feature that claims kind 99", {});
  info.kind = static_cast<softservo::Kind>(99);
  return info;
}

}  // namespace

SOFTSERVO_PLUGIN(unknown_kind_plugin,
                 softservo::describe<softservo::testing::EchoFeature>("test_known_kind", "1.0.0", "echoes its point",
                                                                      {}),
                 of_unknown_kind())
