#include "config/override.hpp"

#include "config/key_depth.hpp"
#include "config/key_path.hpp"
#include "config/source_location.hpp"

#include <vector>

namespace softservo::host {

void apply_override(toml::table& root, const std::string& text) {
  // One override is one KEY=VALUE: a newline would start a second
  // assignment in the TOML text below, silently dropped.
  if (text.find_first_of("\n\r") != std::string::npos) {
    std::string shown = text;
    for (std::size_t i = 0; (i = shown.find_first_of("\n\r", i)) != std::string::npos;)
      shown.replace(i, 1, shown[i] == '\n' ? "\\n" : "\\r");
    throw LocatedError(SourceLoc{"--set " + shown, 0, 0},
                       "an override is one line, KEY=VALUE: give each key its own --set");
  }
  const SourceLoc where{"--set " + text, 0, 0};
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw LocatedError(where, "an override must be KEY=VALUE, e.g. world.camera.roll_deg=30");
  std::vector<KeySegment> path;
  try {
    path = parse_key_path(text.substr(0, eq));
  } catch (const Error& e) {
    throw LocatedError(where, e.what());
  }
  const std::string value_text = text.substr(eq + 1);
  check_key_depth(value_text, where.file, true);  // an inline table's own dotted keys
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value_text, "--set " + text);
  } catch (const toml::parse_error&) {
    // A bare word (controller.plugin=ibvs) is meant as a string.
    toml::table t;
    t.insert("v", value_text);
    parsed = std::move(t);
  }
  toml::table* table = &root;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const auto& seg = path[i];
    toml::node* child = table->get(seg.name);
    if (seg.index >= 0) {
      auto* arr = child ? child->as_array() : nullptr;
      if (!arr) throw LocatedError(where, "'" + seg.name + "' is not an array of tables");
      if (static_cast<std::size_t>(seg.index) >= arr->size())
        throw LocatedError(where, "'" + seg.name + "' has " + std::to_string(arr->size()) + " elements; index " +
                                      std::to_string(seg.index) + " is out of range");
      table = arr->get(static_cast<std::size_t>(seg.index))->as_table();
      if (!table) throw LocatedError(where, "'" + seg.name + "[" + std::to_string(seg.index) + "]' is not a table");
    } else {
      if (!child) child = table->insert(seg.name, toml::table{}).first->second.as_table();
      table = child->as_table();
      if (!table) throw LocatedError(where, "'" + seg.name + "' is not a table");
    }
  }
  const auto& last = path.back();
  toml::node* value = parsed.get("v");
  if (last.index >= 0) {
    auto* arr = table->get(last.name) ? table->get(last.name)->as_array() : nullptr;
    if (!arr || static_cast<std::size_t>(last.index) >= arr->size())
      throw LocatedError(where, "'" + last.name + "[" + std::to_string(last.index) + "]' does not exist");
    std::move(*value).visit([&](auto&& v) { arr->replace(arr->cbegin() + last.index, std::forward<decltype(v)>(v)); });
  } else {
    std::move(*value).visit([&](auto&& v) { table->insert_or_assign(last.name, std::forward<decltype(v)>(v)); });
  }
}

}  // namespace softservo::host
