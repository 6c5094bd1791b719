// A plugin that loads, lists and works, and crashes at exit in a static
// destructor: the scanner child must catch it (it exits as a host would), so
// that a host that used it would not die after its outputs were written.
#include "test_feature.hpp"

#include <csignal>

namespace {

struct CrashesWhenDestroyed {
  ~CrashesWhenDestroyed() { std::raise(SIGSEGV); }
};
CrashesWhenDestroyed at_exit;

}  // namespace

SOFTSERVO_PLUGIN(crashing_at_exit_plugin,
                 softservo::describe<softservo::testing::EchoFeature>("test_crashing_at_exit", "1.0.0",
                                                                      "crashes at exit", {}))
