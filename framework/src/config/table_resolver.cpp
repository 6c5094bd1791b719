#include "config/table_resolver.hpp"

#include "config/node_location.hpp"
#include "config/toml_convert.hpp"
#include "util/suggest.hpp"

#include <algorithm>

namespace softservo::host {

namespace {

const ParamSpec* find_spec(const std::vector<ParamSpec>& specs, const std::string& key) {
  for (const auto& s : specs)
    if (s.name() == key) return &s;
  return nullptr;
}

// Whether some declared name lies under the sub-table `key` ("object" for
// "object.size").
bool is_declared_prefix(const std::vector<ParamSpec>& specs, const std::string& key) {
  const std::string prefix = key + ".";
  for (const auto& s : specs)
    if (s.name().compare(0, prefix.size(), prefix) == 0) return true;
  return false;
}

// Calls on_table for every sub-table (descending into it when it returns
// true) and on_value for every other node, with the dotted key of each.
template <class T, class V>
void walk(toml::table& table, const std::string& prefix, T&& on_table, V&& on_value) {
  for (auto&& [k, v] : table) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (auto* sub = v.as_table()) {
      if (on_table(key, k, v)) walk(*sub, key, on_table, on_value);
    } else {
      on_value(key, k, v);
    }
  }
}

}  // namespace

TableResolver::TableResolver(std::string file, std::vector<std::string>& warnings, std::vector<ResolvedTable>& tables)
    : file_(std::move(file)), warnings_(warnings), tables_(tables) {}

void TableResolver::resolve(toml::table& table, const std::vector<ParamSpec>& specs,
                            const std::vector<std::string>& reserved, const std::string& what, Params& params,
                            std::map<std::string, SourceLoc>& locations) {
  std::vector<std::string> names = reserved;
  for (const auto& s : specs)
    if (!s.is_alias()) names.push_back(s.name());
  auto unknown = [&](const std::string& key, const toml::key& name, const SourceLoc& where) {
    const auto& src = name.source();
    const SourceLoc at{src.path ? *src.path : file_, static_cast<int>(src.begin.line),
                       static_cast<int>(src.begin.column)};
    return LocatedError(at.line > 0 ? at : where, "unknown key '" + key + "' in " + what + did_you_mean(key, names));
  };
  auto on_table = [&](const std::string& key, const toml::key& name, toml::node& node) {
    // A table where a value is declared ({} or [key] for a number, an
    // array, ...) is a type error, never "absent, take the default"; a
    // table under no declared name is an unknown key, even when empty.
    if (std::find(reserved.begin(), reserved.end(), key) != reserved.end()) return false;
    const SourceLoc where = located(key, node);
    const ParamSpec* spec = find_spec(specs, key);
    if (spec && spec->is_alias()) spec = find_spec(specs, spec->alias_of());
    if (spec) throw LocatedError(where, what + " " + key + ": " + type_error(*spec, node));
    if (!is_declared_prefix(specs, key)) throw unknown(key, name, where);
    return true;
  };
  auto on_value = [&](const std::string& key, const toml::key& name, toml::node& node) {
    if (std::find(reserved.begin(), reserved.end(), key) != reserved.end()) return;
    const ParamSpec* spec = find_spec(specs, key);
    const SourceLoc where = located(key, node);
    if (!spec) throw unknown(key, name, where);
    if (spec->is_alias()) throw LocatedError(where, what + " " + key + ": an alias of an undeclared key");
    auto value = node_to_value(node, *spec);
    if (!value) throw LocatedError(where, what + " " + key + ": " + type_error(*spec, node));
    if (auto why = spec->check(*value); !why.empty()) throw LocatedError(where, what + " " + key + ": " + why);
    params.set(key, std::move(*value));
    locations[key] = where;
  };
  rename_deprecated(table, specs, what);
  walk(table, "", on_table, on_value);
  for (const auto& spec : specs) {
    if (spec.is_alias() || params.has(spec.name())) continue;
    if (spec.presence() == ParamSpec::Presence::Required)
      throw LocatedError(loc_of(table, file_),
                         what + ": missing required key '" + spec.name() + "' (" + spec.doc() + ")");
    if (spec.default_value()) {
      params.set(spec.name(), *spec.default_value());
      insert_value(table, spec.name(), *spec.default_value());
    }
  }
  tables_.push_back(ResolvedTable{what, specs, params, locations, loc_of(table, file_)});
}

// Where a value is written: its own source region, or, for a value moved
// from a deprecated name, where the old name wrote it.
SourceLoc TableResolver::located(const std::string& key, const toml::node& node) const {
  SourceLoc where = loc_of(node, file_);
  if (where.line > 0) return where;
  const auto it = moved_.find(key);
  return it == moved_.end() ? where : it->second;
}

// Moves each value given under a deprecated name to its current name, with
// one warning. Both given: an error, unless one comes from --set (an
// override replaces what the file says, whichever name either uses).
void TableResolver::rename_deprecated(toml::table& table, const std::vector<ParamSpec>& specs,
                                      const std::string& what) {
  for (const auto& alias : specs) {
    if (!alias.is_alias()) continue;
    const std::string& current = alias.alias_of();
    const std::size_t dot = alias.name().rfind('.');
    toml::table* parent = dot == std::string::npos ? &table : table.at_path(alias.name().substr(0, dot)).as_table();
    if (!parent) continue;
    const std::string leaf = dot == std::string::npos ? alias.name() : alias.name().substr(dot + 1);
    toml::node* old_node = parent->get(leaf);
    if (!old_node) continue;
    const SourceLoc where = loc_of(*old_node, file_);
    warnings_.push_back("warning: " + where.str() + ": " + what + " '" + alias.name() + "' is deprecated; it is now '" +
                        current + "'");
    if (const toml::node* now = table.at_path(current).node()) {
      const bool old_is_override = where.file.rfind("--set ", 0) == 0;
      const bool now_is_override = loc_of(*now, file_).file.rfind("--set ", 0) == 0;
      if (old_is_override == now_is_override)
        throw LocatedError(
            where, what + " " + alias.name() + " is the deprecated name of " + current + "; give only " + current);
      if (now_is_override) {
        parent->erase(leaf);
        continue;
      }
    }
    const std::size_t cdot = current.rfind('.');
    if (cdot != std::string::npos && !table.at_path(current.substr(0, cdot)).as_table())
      throw LocatedError(where, what + " " + alias.name() + ": rename it to " + current);
    toml::table& target = cdot == std::string::npos ? table : *table.at_path(current.substr(0, cdot)).as_table();
    old_node->visit([&](auto&& v) { target.insert_or_assign(current.substr(cdot + 1), v); });
    moved_[current] = where;  // the copy has no source region of its own
    parent->erase(leaf);
  }
}

}  // namespace softservo::host
