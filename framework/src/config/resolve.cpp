#include "config/resolve.hpp"

#include "config/component_tables.hpp"
#include "config/host_tables.hpp"
#include "config/node_location.hpp"
#include "config/table_resolver.hpp"
#include "util/suggest.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <sstream>

namespace softservo::host {

namespace {

// A top-level table: the host's own (config/host_tables.hpp) or a kind's.
struct TopLevel {
  std::string name;
  bool array;
  bool required;
};

// In the order a pipeline file is written: [task], the component tables in
// the kinds table's order, then the host's other tables.
std::vector<TopLevel> top_level() {
  std::vector<TopLevel> out;
  const auto& host = top_level_tables();
  auto add_host = [&](const TopLevelTable& t) { out.push_back({t.name, t.array, t.required}); };
  auto it = host.begin();
  if (it != host.end() && std::string(it->name) == "task") add_host(*it++);
  for (const KindRow& k : kKinds) out.push_back({std::string(k.table), k.array, k.required});
  std::for_each(it, host.end(), add_host);
  return out;
}

// Every top-level entry is a known table of the right shape (table or array
// of tables), and every required one is there; an absent [task] is added
// empty (all its keys have defaults).
void check_top_level_tables(toml::table& root, const std::string& file) {
  const std::vector<TopLevel> tables = top_level();
  std::vector<std::string> known;
  known.reserve(tables.size());
  for (const auto& t : tables) known.push_back(t.name);
  for (auto&& [k, v] : root) {
    const std::string key(k.str());
    const TopLevel* t = nullptr;
    for (const auto& tt : tables)
      if (key == tt.name) t = &tt;
    const SourceLoc where = loc_of(v, file);
    if (!t) throw LocatedError(where, "unknown table '" + key + "'" + did_you_mean(key, known));
    // `observers = []` is an array of no tables (toml++ calls no empty array
    // one of tables): a required array then says it is empty.
    const bool empty_array = v.is_array() && v.as_array()->empty();
    if (t->array && !v.is_array_of_tables() && !empty_array)
      throw LocatedError(where, "'" + key + "' must be an array of tables: write [[" + key + "]]");
    if (!t->array && !v.is_table()) throw LocatedError(where, "'" + key + "' must be a table: write [" + key + "]");
  }
  for (const auto& t : tables) {
    if (t.required && !root.contains(t.name)) {
      if (t.name == "task") {
        root.insert("task", toml::table{});
        continue;
      }
      // Nowhere in the file: its first line, so the message still has a file:line:col.
      throw LocatedError(SourceLoc{file, 1, 1},
                         "missing table [" + std::string(t.array ? "[" : "") + t.name + (t.array ? "]" : "") + "]");
    }
  }
}

}  // namespace

std::vector<std::string> plugin_paths_of(const toml::table& root, const std::string& file) {
  std::vector<std::string> out;
  if (auto* arr = root["plugins"]["paths"].as_array()) {
    const auto base = std::filesystem::path(file).parent_path();
    for (auto& n : *arr)
      if (auto s = n.value<std::string>()) {
        std::filesystem::path p(*s);
        out.push_back((p.is_absolute() ? p : base / p).string());
      }
  }
  return out;
}

PipelineConfig resolve_pipeline(toml::table& root, const std::string& file, const Registry& registry) {
  PipelineConfig cfg;
  cfg.path = file;
  cfg.base_dir = std::filesystem::path(file).parent_path().string();
  if (cfg.base_dir.empty()) cfg.base_dir = ".";
  TableResolver resolver(file, cfg.warnings, cfg.tables);

  check_top_level_tables(root, file);

  auto host_table = [&](const char* name, const std::vector<ParamSpec>& specs, auto&& read) {
    if (!root.contains(name)) root.insert(name, toml::table{});
    Params p;
    std::map<std::string, SourceLoc> locs;
    resolver.resolve(*root[name].as_table(), specs, {}, std::string("[") + name + "]", p, locs);
    return read_located(locs, loc_of(*root[name].as_table(), file), [&] { return read(p); });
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
  cfg.progress = host_table("progress", progress_params(), progress_settings);
  if (auto* faults = root["faults"].as_array())
    for (std::size_t i = 0; i < faults->size(); ++i) {
      auto& t = *faults->get(i)->as_table();
      Params p;
      std::map<std::string, SourceLoc> locs;
      resolver.resolve(t, fault_params(), {}, "[faults[" + std::to_string(i) + "]]", p, locs);
      cfg.faults.push_back(read_located(locs, loc_of(t, file), [&] { return fault_spec(p, loc_of(t, file)); }));
    }
  host_table("plugins", plugins_params(), [](const Params&) { return 0; });
  cfg.plugin_paths = plugin_paths_of(root, file);

  resolve_component_tables(root, registry, resolver, cfg);

  std::ostringstream out;
  out << root << "\n";
  cfg.resolved_toml = out.str();
  return cfg;
}

}  // namespace softservo::host
