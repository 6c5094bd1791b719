// A valid feature plugin that announces every process it is loaded into: it
// appends that process's pid to $SOFTSERVO_TEST_LOAD_LOG when its static
// constructors run. tests/unit/test_loader.cpp proves with it that the host
// loads a library only when the pipeline uses one of its components (the
// scanner child's load is the only other line).
#include "test_feature.hpp"

#include <unistd.h>
#include <cstdio>
#include <cstdlib>

namespace {

const bool announced = [] {
  if (const char* log = std::getenv("SOFTSERVO_TEST_LOAD_LOG")) {
    if (std::FILE* f = std::fopen(log, "a")) {
      std::fprintf(f, "%d\n", static_cast<int>(::getpid()));
      std::fclose(f);
    }
  }
  return true;
}();

}  // namespace

SOFTSERVO_PLUGIN(announcing_plugin,
                 softservo::describe<softservo::testing::EchoFeature>("test_announcing", "1.0.0",
                                                                      "echoes its point; announces its loads", {}))
