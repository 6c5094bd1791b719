// Where a parsed TOML node was written, as the SourceLoc of messages.
#pragma once

#include "config/source_location.hpp"

#include <toml++/toml.h>

#include <string>

namespace softservo::host {

// The node's own source region; `fallback_file` when toml++ recorded no
// path (a node an override or a default inserted has line 0).
inline SourceLoc loc_of(const toml::node& n, const std::string& fallback_file) {
  const auto& src = n.source();
  return SourceLoc{src.path ? *src.path : fallback_file, static_cast<int>(src.begin.line),
                   static_cast<int>(src.begin.column)};
}

}  // namespace softservo::host
