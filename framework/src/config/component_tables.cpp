#include "config/component_tables.hpp"

#include "config/host_tables.hpp"
#include "config/node_location.hpp"
#include "config/table_resolver.hpp"
#include "plugin/registry.hpp"
#include "util/suggest.hpp"

#include <string>

namespace softservo::host {

namespace {

// The host's keys of each kind's table: none, except where a kind says.
template <class I>
const std::vector<ParamSpec>& host_keys_of(KindTag<I>) {
  static const std::vector<ParamSpec> none;
  return none;
}
const std::vector<ParamSpec>& host_keys_of(KindTag<Feature>) { return feature_host_params(); }

// Where each kind's resolved tables go in a PipelineConfig.
void store(KindTag<World>, ComponentConfig c, PipelineConfig& cfg) { cfg.world = std::move(c); }
void store(KindTag<Camera>, ComponentConfig c, PipelineConfig& cfg) { cfg.camera = std::move(c); }
void store(KindTag<Tracker>, ComponentConfig c, PipelineConfig& cfg) { cfg.tracker = std::move(c); }
void store(KindTag<Feature>, ComponentConfig c, PipelineConfig& cfg) {
  FeatureConfig f;
  static_cast<ComponentConfig&>(f) = std::move(c);
  auto host = read_located(f.key_locations, f.where, [&] { return feature_host_settings(f.params); });
  f.points = std::move(host.points);
  f.target = std::move(host.target);
  cfg.features.push_back(std::move(f));
}
void store(KindTag<Estimator>, ComponentConfig c, PipelineConfig& cfg) { cfg.estimator = std::move(c); }
void store(KindTag<Controller>, ComponentConfig c, PipelineConfig& cfg) { cfg.controller = std::move(c); }
void store(KindTag<Robot>, ComponentConfig c, PipelineConfig& cfg) { cfg.robots.push_back(std::move(c)); }
void store(KindTag<Observer>, ComponentConfig c, PipelineConfig& cfg) { cfg.observers.push_back(std::move(c)); }

// One component table: its `plugin`, looked up as a component of the row's
// kind, then every other key against that component's declarations and
// the host's keys of the kind.
ComponentConfig resolve_component(toml::table& table, const std::string& name, const KindRow& row,
                                  const std::vector<ParamSpec>& host_specs, const Registry& registry,
                                  TableResolver& resolver) {
  const std::string& file = resolver.file();
  ComponentConfig c;
  c.table = name;
  c.kind = row.kind;
  c.where = loc_of(table, file);
  toml::node* plugin = table.get("plugin");
  if (!plugin) throw LocatedError(c.where, "[" + name + "] needs a 'plugin' key naming " + with_article(row.name));
  auto plugin_name = plugin->value<std::string>();
  if (!plugin_name) throw LocatedError(loc_of(*plugin, file), "[" + name + "] plugin must be a string");
  c.plugin = *plugin_name;
  try {
    c.component = &registry.get(c.plugin, row.kind);
  } catch (const PluginError& e) {
    throw LocatedError(loc_of(*plugin, file), e.what());
  }
  std::vector<ParamSpec> specs = c.component->info.params;
  specs.insert(specs.end(), host_specs.begin(), host_specs.end());
  resolver.resolve(table, specs, {"plugin"}, "[" + name + "] (" + c.plugin + ")", c.params, c.key_locations);
  return c;
}

}  // namespace

const std::vector<ParamSpec>& host_keys(Kind kind) {
  return visit_kind(kind, [](auto tag) -> const std::vector<ParamSpec>& { return host_keys_of(tag); });
}

std::string table_header(const KindRow& row) {
  const std::string table(row.table);
  return row.array ? "[[" + table + "]]" : "[" + table + "]";
}

void resolve_component_tables(toml::table& root, const Registry& registry, TableResolver& resolver,
                              PipelineConfig& cfg) {
  for_each_kind([&](auto tag) {
    const KindRow& row = tag.row;
    const std::string table(row.table);
    toml::node* node = root.get(table);
    if (!node) return;  // an optional table left out
    if (!row.array) {
      store(tag, resolve_component(*node->as_table(), table, row, host_keys_of(tag), registry, resolver), cfg);
      return;
    }
    auto& elements = *node->as_array();
    if (row.required && elements.empty())
      throw LocatedError(loc_of(elements, resolver.file()), table_header(row) + " is empty");
    for (std::size_t i = 0; i < elements.size(); ++i)
      store(tag,
            resolve_component(*elements.get(i)->as_table(), table + "[" + std::to_string(i) + "]", row,
                              host_keys_of(tag), registry, resolver),
            cfg);
  });
}

}  // namespace softservo::host
