// What `softservo plugins` and `softservo inspect` show, as data
// (softservo/host.hpp's ComponentDescription): from each component's own
// declaration in its library, and from the host's tables.
#pragma once

#include "plugin/registry.hpp"
#include "softservo/host.hpp"

#include <optional>
#include <string>
#include <vector>

namespace softservo::host {

ComponentDescription describe_component(const RegisteredComponent& c);
// Every component of the registry, in search order (loads every library).
std::vector<ComponentDescription> describe_components(const Registry& registry);
// "task", "safety", "filter", "realtime", "faults", "plugins": the host's
// own tables; nullopt for any other name.
std::optional<ComponentDescription> describe_host_table(const std::string& name);
// The table's heading as `inspect` prints it: "[task]", "[[faults]]".
std::string host_table_heading(const std::string& name);

}  // namespace softservo::host
