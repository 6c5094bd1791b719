#include "plugin/library_index.hpp"

#include <sstream>

namespace softservo::host {

namespace {

// Names and reasons are one printable line each; a tab or a line break in
// a component's name (nothing forbids it) would break the format, so both
// are replaced.
std::string one_field(const std::string& s) {
  std::string out = s;
  for (char& c : out)
    if (c == '\t' || c == '\n' || c == '\r') c = ' ';
  return out;
}

}  // namespace

std::optional<Kind> kind_named(const std::string& name) {
  if (const KindRow* row = find_kind(name)) return row->kind;
  return std::nullopt;
}

std::string encode_index(const LibraryIndex& index) {
  std::string out;
  for (const auto& c : index.components)
    out += "component\t" + std::string(to_string(c.kind)) + "\t" + one_field(c.name) + "\n";
  for (const auto& s : index.skipped) out += "skipped\t" + one_field(s) + "\n";
  if (index.refused) out += "refused\t" + one_field(*index.refused) + "\n";
  return out;
}

std::optional<LibraryIndex> decode_index(const std::string& text) {
  LibraryIndex index;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto tab = line.find('\t');
    if (tab == std::string::npos) return std::nullopt;
    const std::string what = line.substr(0, tab), rest = line.substr(tab + 1);
    if (what == "component") {
      const auto tab2 = rest.find('\t');
      if (tab2 == std::string::npos) return std::nullopt;
      const auto kind = kind_named(rest.substr(0, tab2));
      if (!kind) return std::nullopt;
      index.components.push_back({rest.substr(tab2 + 1), *kind});
    } else if (what == "skipped") {
      index.skipped.push_back(rest);
    } else if (what == "refused") {
      index.refused = rest;
    } else {
      return std::nullopt;
    }
  }
  // A library is refused or lists something: an empty index is not one we wrote.
  if (!index.refused && index.components.empty() && index.skipped.empty()) return std::nullopt;
  return index;
}

}  // namespace softservo::host
