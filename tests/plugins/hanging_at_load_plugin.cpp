// A plugin whose static constructor hangs while SOFTSERVO_TEST_HANG_AT_LOAD
// is set (a library waiting on a device, a lock or a network share as it
// loads): the scanner child is killed at the probe's timeout. Without the
// variable it loads, lists and works, so a test can show that the hang was
// not remembered.
#include "test_feature.hpp"

#include <chrono>
#include <cstdlib>
#include <thread>

namespace {

struct HangsWhileLoading {
  HangsWhileLoading() {
    while (std::getenv("SOFTSERVO_TEST_HANG_AT_LOAD")) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
};
const HangsWhileLoading at_load;

}  // namespace

SOFTSERVO_PLUGIN(hanging_at_load_plugin,
                 softservo::describe<softservo::testing::EchoFeature>("test_hanging_at_load", "1.0.0",
                                                                      "hangs while loading when told to", {}))
