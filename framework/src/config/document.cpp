#include "config/document.hpp"

#include "config/host_tables.hpp"
#include "config/key_depth.hpp"
#include "config/toml_convert.hpp"
#include "plugin/registry.hpp"
#include "util/suggest.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace softservo::host {

struct ConfigDocument::Impl {
  toml::table root;
  std::string path;
};

ConfigDocument::ConfigDocument(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ConfigDocument::ConfigDocument(ConfigDocument&&) noexcept = default;
ConfigDocument& ConfigDocument::operator=(ConfigDocument&&) noexcept = default;
ConfigDocument::~ConfigDocument() = default;

std::vector<KeySegment> parse_key_path(const std::string& key) {
  std::vector<KeySegment> out;
  std::size_t i = 0;
  while (i < key.size()) {
    const std::size_t end = key.find_first_of(".[", i);
    KeySegment seg{key.substr(i, end == std::string::npos ? std::string::npos : end - i), -1};
    i = end == std::string::npos ? key.size() : end;
    if (i < key.size() && key[i] == '[') {
      const std::size_t close = key.find(']', i);
      if (close == std::string::npos) throw Error("bad key '" + key + "': missing ']'");
      try {
        std::size_t used = 0;
        seg.index = std::stoi(key.substr(i + 1, close - i - 1), &used);
        if (used != close - i - 1 || seg.index < 0) throw std::invalid_argument("index");
      } catch (const std::exception&) {
        throw Error("bad key '" + key + "': array index must be a non-negative integer");
      }
      i = close + 1;
    }
    if (seg.name.empty()) throw Error("bad key '" + key + "': empty name");
    out.push_back(seg);
    if (i < key.size()) {
      if (key[i] != '.') throw Error("bad key '" + key + "': expected '.' after ']'");
      ++i;
      if (i == key.size()) throw Error("bad key '" + key + "': ends with '.'");
    }
  }
  if (out.empty()) throw Error("empty key");
  return out;
}

namespace {

// Applies one "KEY=VALUE" override to the document.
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
    value->visit([&](auto&& v) { arr->replace(arr->cbegin() + last.index, std::move(v)); });
  } else {
    value->visit([&](auto&& v) { table->insert_or_assign(last.name, std::move(v)); });
  }
}

SourceLoc loc_of(const toml::node& n, const std::string& fallback_file) {
  const auto& src = n.source();
  return SourceLoc{src.path ? *src.path : fallback_file, static_cast<int>(src.begin.line),
                   static_cast<int>(src.begin.column)};
}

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

// Validation of one table against a list of ParamSpec (component or host).
class TableResolver {
 public:
  TableResolver(std::string file, std::vector<std::string>& warnings) : file_(std::move(file)), warnings_(warnings) {}

  // Fills `params` and `locations` from `table`; inserts defaults into
  // `table` so the resolved document is complete. `reserved` keys are
  // skipped (handled by the caller). `what` names the table in messages.
  void resolve(toml::table& table, const std::vector<ParamSpec>& specs, const std::vector<std::string>& reserved,
               const std::string& what, Params& params, std::map<std::string, SourceLoc>& locations) {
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
  }

 private:
  // Where a value is written: its own source region, or, for a value moved
  // from a deprecated name, where the old name wrote it.
  SourceLoc located(const std::string& key, const toml::node& node) const {
    SourceLoc where = loc_of(node, file_);
    if (where.line > 0) return where;
    const auto it = moved_.find(key);
    return it == moved_.end() ? where : it->second;
  }
  std::map<std::string, SourceLoc> moved_;  // current name -> where the deprecated one was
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
  // Moves each value given under a deprecated name to its current name, with
  // one warning. Both given: an error, unless one comes from --set (an
  // override replaces what the file says, whichever name either uses).
  void rename_deprecated(toml::table& table, const std::vector<ParamSpec>& specs, const std::string& what) {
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
      warnings_.push_back("warning: " + where.str() + ": " + what + " '" + alias.name() +
                          "' is deprecated; it is now '" + current + "'");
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
  std::string file_;
  std::vector<std::string>& warnings_;
};

std::string table_name(const TopLevelTable& t, std::size_t i) {
  return t.array ? std::string(t.name) + "[" + std::to_string(i) + "]" : std::string(t.name);
}

// Every top-level entry is a known table of the right shape (table or array
// of tables), and every required one is there; an absent [task] is added
// empty (all its keys have defaults).
void check_top_level_tables(toml::table& root, const std::string& file) {
  std::vector<std::string> known;
  for (const auto& t : top_level_tables()) known.push_back(t.name);
  for (auto&& [k, v] : root) {
    const std::string key(k.str());
    const TopLevelTable* t = nullptr;
    for (const auto& tt : top_level_tables())
      if (key == tt.name) t = &tt;
    const SourceLoc where = loc_of(v, file);
    if (!t) throw LocatedError(where, "unknown table '" + key + "'" + did_you_mean(key, known));
    if (t->array && !v.is_array_of_tables())
      throw LocatedError(where, "'" + key + "' must be an array of tables: write [[" + key + "]]");
    if (!t->array && !v.is_table()) throw LocatedError(where, "'" + key + "' must be a table: write [" + key + "]");
  }
  for (const auto& t : top_level_tables()) {
    if (t.required && !root.contains(t.name)) {
      if (std::string(t.name) == "task") {
        root.insert("task", toml::table{});
        continue;
      }
      // Nowhere in the file: its first line, so the message still has a file:line:col.
      throw LocatedError(SourceLoc{file, 1, 1},
                         std::string("missing table [") + (t.array ? "[" : "") + t.name + (t.array ? "]" : "") + "]");
    }
  }
}

}  // namespace

ConfigDocument ConfigDocument::parse(const std::string& text, const std::string& name,
                                     const std::vector<std::string>& overrides) {
  auto impl = std::make_unique<Impl>();
  impl->path = name;
  check_key_depth(text, name);
  try {
    impl->root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw LocatedError(SourceLoc{name, static_cast<int>(b.line), static_cast<int>(b.column)},
                       "syntax error: " + std::string(e.description()));
  }
  for (const auto& o : overrides) apply_override(impl->root, o);
  return ConfigDocument(std::move(impl));
}

ConfigDocument ConfigDocument::load(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LocatedError(SourceLoc{path, 0, 0}, "cannot read the pipeline file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path, overrides);
}

void ConfigDocument::append_table(const std::string& array, const std::vector<std::string>& keys,
                                  const std::string& origin) {
  toml::table table;
  for (const auto& kv : keys) {
    const std::size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw LocatedError(SourceLoc{origin, 0, 0}, "not KEY=VALUE: " + kv);
    toml::table parsed;
    try {
      parsed = toml::parse(kv.substr(0, eq) + " = " + kv.substr(eq + 1), origin);
    } catch (const toml::parse_error& e) {
      throw LocatedError(SourceLoc{origin, 0, 0}, "syntax error in " + kv + ": " + std::string(e.description()));
    }
    // Moved, not copied: the values keep `origin` as where they are written.
    for (auto&& entry : parsed) {
      const toml::key& key = entry.first;  // named, not a structured binding: lambdas capture it
      entry.second.visit([&](auto&& value) { table.insert_or_assign(key, std::move(value)); });
    }
  }
  toml::node* existing = impl_->root.get(array);
  if (!existing) existing = impl_->root.insert(array, toml::array{}).first->second.as_array();
  toml::array* tables = existing ? existing->as_array() : nullptr;
  if (!tables)
    throw LocatedError(SourceLoc{origin, 0, 0}, "'" + array + "' in the pipeline file is not [[" + array + "]]");
  tables->push_back(std::move(table));
}

std::vector<std::string> ConfigDocument::plugin_paths() const {
  std::vector<std::string> out;
  if (auto* arr = impl_->root["plugins"]["paths"].as_array()) {
    const auto base = std::filesystem::path(impl_->path).parent_path();
    for (auto& n : *arr)
      if (auto s = n.value<std::string>()) {
        std::filesystem::path p(*s);
        out.push_back((p.is_absolute() ? p : base / p).string());
      }
  }
  return out;
}

PipelineConfig ConfigDocument::resolve(const Registry& registry) {
  auto& root = impl_->root;
  const std::string& file = impl_->path;
  PipelineConfig cfg;
  cfg.path = file;
  cfg.base_dir = std::filesystem::path(file).parent_path().string();
  if (cfg.base_dir.empty()) cfg.base_dir = ".";
  TableResolver resolver(file, cfg.warnings);
  // Validates one table and records it (declarations, values, locations).
  auto resolve_table = [&](toml::table& table, const std::vector<ParamSpec>& specs,
                           const std::vector<std::string>& reserved, const std::string& what, Params& params,
                           std::map<std::string, SourceLoc>& locations) {
    resolver.resolve(table, specs, reserved, what, params, locations);
    cfg.tables.push_back(ResolvedTable{what, specs, params, locations, loc_of(table, file)});
  };

  check_top_level_tables(root, file);

  // A value that passed its declaration but does not fit its member (an
  // index beyond int) is located at its key.
  auto located = [](const std::map<std::string, SourceLoc>& locs, const SourceLoc& table_loc, auto&& read) {
    try {
      return read();
    } catch (const ConfigError& e) {
      auto it = locs.find(e.key());
      throw LocatedError(it == locs.end() ? table_loc : it->second, e.what());
    }
  };
  auto host_table = [&](const char* name, const std::vector<ParamSpec>& specs, auto&& read) {
    if (!root.contains(name)) root.insert(name, toml::table{});
    Params p;
    std::map<std::string, SourceLoc> locs;
    resolve_table(*root[name].as_table(), specs, {}, std::string("[") + name + "]", p, locs);
    return located(locs, loc_of(*root[name].as_table(), file), [&] { return read(p); });
  };
  cfg.task = host_table("task", task_params(), task_settings);
  cfg.safety = host_table("safety", safety_params(), safety_settings);
  cfg.realtime = host_table("realtime", realtime_params(), realtime_settings);
  // A spin tail as long as the period would busy-wait through every cycle.
  if (static_cast<double>(cfg.realtime.spin_us) * 1e-6 >= cfg.task.period) {
    const toml::node* n = root["realtime"]["spin_us"].node();
    throw LocatedError(n ? loc_of(*n, file) : loc_of(*root["realtime"].node(), file),
                       fmt::format("[realtime] spin_us: {} us is not shorter than the period {:g} us; use at most a "
                                   "fraction of it, e.g. spin_us = {}",
                                   cfg.realtime.spin_us, cfg.task.period * 1e6,
                                   static_cast<long>(std::max(1.0, cfg.task.period * 1e6 / 10))));
  }
  cfg.filter = host_table("filter", filter_params(), filter_settings);
  if (auto* faults = root["faults"].as_array())
    for (std::size_t i = 0; i < faults->size(); ++i) {
      auto& t = *faults->get(i)->as_table();
      Params p;
      std::map<std::string, SourceLoc> locs;
      resolve_table(t, fault_params(), {}, "[faults[" + std::to_string(i) + "]]", p, locs);
      cfg.faults.push_back(located(locs, loc_of(t, file), [&] { return fault_spec(p, loc_of(t, file)); }));
    }
  host_table("plugins", plugins_params(), [](const Params&) { return 0; });
  cfg.plugin_paths = plugin_paths();

  auto component = [&](toml::table& table, const std::string& name, Kind kind,
                       const std::vector<ParamSpec>& host_specs) {
    ComponentConfig c;
    c.table = name;
    c.kind = kind;
    c.where = loc_of(table, file);
    toml::node* plugin = table.get("plugin");
    if (!plugin)
      throw LocatedError(c.where, "[" + name + "] needs a 'plugin' key naming " + with_article(to_string(kind)));
    auto plugin_name = plugin->value<std::string>();
    if (!plugin_name) throw LocatedError(loc_of(*plugin, file), "[" + name + "] plugin must be a string");
    c.plugin = *plugin_name;
    try {
      c.component = &registry.get(c.plugin, kind);
    } catch (const PluginError& e) {
      throw LocatedError(loc_of(*plugin, file), e.what());
    }
    std::vector<ParamSpec> specs = c.component->info.params;
    specs.insert(specs.end(), host_specs.begin(), host_specs.end());
    resolve_table(table, specs, {"plugin"}, "[" + name + "] (" + c.plugin + ")", c.params, c.key_locations);
    return c;
  };
  auto single = [&](const char* name, Kind kind) { return component(*root[name].as_table(), name, kind, {}); };
  if (root.contains("world")) cfg.world = single("world", Kind::World);
  if (root.contains("camera")) cfg.camera = single("camera", Kind::Camera);
  cfg.tracker = single("tracker", Kind::Tracker);
  cfg.estimator = single("estimator", Kind::Estimator);
  cfg.controller = single("controller", Kind::Controller);
  const auto& feature_tables = *root["features"].as_array();
  if (feature_tables.empty()) throw LocatedError(loc_of(feature_tables, file), "[[features]] is empty");
  for (std::size_t i = 0; i < feature_tables.size(); ++i) {
    auto& t = *root["features"].as_array()->get(i)->as_table();
    FeatureConfig f;
    static_cast<ComponentConfig&>(f) =
        component(t, table_name({"features", true, true}, i), Kind::Feature, feature_host_params());
    auto host = located(f.key_locations, f.where, [&] { return feature_host_settings(f.params); });
    f.points = std::move(host.points);
    f.target = std::move(host.target);
    cfg.features.push_back(std::move(f));
  }
  auto& robot_tables = *root["robots"].as_array();
  if (robot_tables.empty()) throw LocatedError(loc_of(robot_tables, file), "[[robots]] is empty");
  for (std::size_t i = 0; i < robot_tables.size(); ++i)
    cfg.robots.push_back(
        component(*robot_tables.get(i)->as_table(), table_name({"robots", true, true}, i), Kind::Robot, {}));
  // Optional, any number; each is validated like every component table.
  if (auto* observer_tables = root["observers"].as_array())
    for (std::size_t i = 0; i < observer_tables->size(); ++i)
      cfg.observers.push_back(component(*observer_tables->get(i)->as_table(), table_name({"observers", true, false}, i),
                                        Kind::Observer, {}));

  std::ostringstream out;
  out << root << "\n";
  cfg.resolved_toml = out.str();
  return cfg;
}

}  // namespace softservo::host
