#include "api/describe.hpp"

#include "config/component_tables.hpp"
#include "config/host_tables.hpp"

#include <nlohmann/json.hpp>

namespace softservo::host {

namespace {

const char* presence_name(ParamSpec::Presence p) {
  switch (p) {
    case ParamSpec::Presence::Defaulted:
      return "default";
    case ParamSpec::Presence::Required:
      return "required";
    case ParamSpec::Presence::Optional:
      break;
  }
  return "optional";
}

std::vector<ParameterDescription> describe_params(const std::vector<ParamSpec>& specs) {
  std::vector<ParameterDescription> out;
  for (const auto& p : specs) {
    if (p.is_alias()) continue;  // a former name: accepted with a warning, not documented
    ParameterDescription d;
    d.name = p.name();
    d.type = to_string(p.type());
    d.size = p.size();
    d.scalar_ok = p.scalar_ok();
    d.presence = presence_name(p.presence());
    if (p.presence() == ParamSpec::Presence::Defaulted) d.value = to_string(*p.default_value());
    d.range = p.describe_range();
    d.unit = p.unit();
    d.doc = p.doc();
    out.push_back(std::move(d));
  }
  return out;
}

const std::vector<std::pair<std::string, const std::vector<ParamSpec>*>>& host_tables() {
  static const std::vector<std::pair<std::string, const std::vector<ParamSpec>*>> tables{
      {"task", &task_params()},         {"safety", &safety_params()}, {"plugins", &plugins_params()},
      {"realtime", &realtime_params()}, {"faults", &fault_params()},  {"filter", &filter_params()},
      {"progress", &progress_params()}};
  return tables;
}

nlohmann::json param_json(const ParameterDescription& p) {
  return {{"name", p.name},
          {"type", p.type},
          {"size", p.size >= 0 ? nlohmann::json(p.size) : nlohmann::json(nullptr)},
          {"scalar_ok", p.scalar_ok},
          {"presence", p.presence},
          {"default", p.value ? nlohmann::json(*p.value) : nlohmann::json(nullptr)},
          {"range", p.range},
          {"unit", p.unit},
          {"doc", p.doc}};
}

nlohmann::json params_json(const std::vector<ParameterDescription>& ps) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : ps) a.push_back(param_json(p));
  return a;
}

nlohmann::json component_json(const ComponentDescription& c) {
  return {{"kind", c.kind},
          {"name", c.name},
          {"version", c.version},
          {"description", c.description},
          {"library", c.library},
          {"library_path", c.library_path},
          {"sdk_version", c.sdk_version},
          {"abi_major", c.abi_major},
          {"api_minor", c.api_minor},
          {"compiler", c.compiler},
          {"traits", c.traits},
          {"parameters", params_json(c.parameters)},
          {"host_keys", params_json(c.host_keys)}};
}

}  // namespace

ComponentDescription describe_component(const RegisteredComponent& c) {
  ComponentDescription d;
  d.kind = to_string(c.info.kind);
  d.name = c.info.name;
  d.version = c.info.version;
  d.description = c.info.description;
  d.library = c.descriptor.library;
  d.library_path = c.library_path;
  d.sdk_version = c.descriptor.sdk_version;
  d.compiler = c.descriptor.compiler;
  d.abi_major = static_cast<int>(c.descriptor.abi_major);
  d.api_minor = static_cast<int>(c.descriptor.api_minor);
  d.traits = c.info.traits;
  d.parameters = describe_params(c.info.params);
  if (find_kind(c.info.kind)) d.host_keys = describe_params(host_keys(c.info.kind));
  return d;
}

std::vector<ComponentDescription> describe_components(const Registry& registry) {
  std::vector<ComponentDescription> out;
  for (const auto& c : registry.components()) out.push_back(describe_component(c));
  return out;
}

std::optional<ComponentDescription> describe_host_table(const std::string& name) {
  for (const auto& [table, specs] : host_tables()) {
    if (name != table) continue;
    ComponentDescription d;
    d.kind = "table";
    d.name = table;
    d.description = "a table of the pipeline file, read by the host";
    d.parameters = describe_params(*specs);
    return d;
  }
  return std::nullopt;
}

std::string host_table_heading(const std::string& name) { return name == "faults" ? "[[faults]]" : "[" + name + "]"; }

}  // namespace softservo::host

namespace softservo {

std::string to_json(const ComponentDescription& c) { return host::component_json(c).dump(2) + "\n"; }

std::string to_json(const std::vector<ComponentDescription>& components) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& c : components) a.push_back(host::component_json(c));
  return a.dump(2) + "\n";
}

}  // namespace softservo
