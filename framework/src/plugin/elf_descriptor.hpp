// Reads a plugin's ABI descriptor straight from the library file, without
// loading it: docs/architecture.md §3, rule 1 (no plugin code runs before the check).
#pragma once

#include "softservo/version.hpp"

#include <string>
#include <variant>

namespace softservo::host {

// The descriptor, or a one-line reason it could not be read (not an ELF
// file, no descriptor section: "not a softservo plugin", truncated, ...).
std::variant<PluginDescriptor, std::string> read_descriptor(const std::string& path);

// Empty when the descriptor is compatible with this host; otherwise a
// one-line reason that names both versions.
std::string check_descriptor(const PluginDescriptor& d);

// "16-byte aligned via malloc", for a SOFTSERVO_EIGEN_HEAP_ABI value.
std::string describe_eigen_heap(std::uint32_t abi);

}  // namespace softservo::host
