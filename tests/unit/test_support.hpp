// Helpers shared by the host's unit tests.
#pragma once

#include "../command_runner.hpp"
#include "plugin/registry.hpp"

#include <array>
#include <cstdio>
#include <memory>
#include <string>

namespace softservo::testing {

// A registry with every in-tree plugin of this build.
inline std::unique_ptr<host::Registry> build_registry() {
  auto r = std::make_unique<host::Registry>();
  r->add_directory(SOFTSERVO_PLUGIN_DIR);
  return r;
}

inline std::string source_path(const std::string& rel) { return std::string(SOFTSERVO_SOURCE_DIR) + "/" + rel; }
inline std::string host_binary() { return std::string(SOFTSERVO_BINARY_DIR) + "/bin/softservo"; }

}  // namespace softservo::testing
