// What a plugin library holds, as the scanner child (plugin/load_probe.hpp)
// found it: the names and kinds of its components, or the one-line reason it
// was refused. The host keeps this index for every library on the search
// path and loads a library into its own process only when a pipeline asks
// for one of its components (docs/architecture.md §3, rule 3).
//
// The index travels from the child to the host and into the probe cache as
// text, one finding per line:
//   component <TAB> kind <TAB> name
//   skipped   <TAB> reason        (a component without a name or factory)
//   refused   <TAB> reason        (the library cannot be used at all)
#pragma once

#include "softservo/component.hpp"

#include <optional>
#include <string>
#include <vector>

namespace softservo::host {

struct IndexedComponent {
  std::string name;
  Kind kind;
};

struct LibraryIndex {
  std::vector<IndexedComponent> components;
  std::vector<std::string> skipped;  // one line each
  std::optional<std::string> refused;
};

std::string encode_index(const LibraryIndex& index);
// nullopt when the text is not an index this host wrote (a kind it does not
// know, a line it cannot read): the library is then scanned again.
std::optional<LibraryIndex> decode_index(const std::string& text);

// The kind named `name` ("feature", ...), if this host has one.
std::optional<Kind> kind_named(const std::string& name);

}  // namespace softservo::host
