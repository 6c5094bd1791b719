// Resolution of a parsed pipeline file: every table validated against what
// is declared for it, defaults filled, and the result as plain settings.
#pragma once

#include "config/pipeline_config.hpp"

#include <toml++/toml.h>

#include <string>
#include <vector>

namespace softservo::host {

class Registry;

// Checks the top-level tables (known, of their shape, the required ones
// there), resolves the host's own tables ([task], [safety], [realtime],
// [filter], [[faults]], [plugins]) and then the component tables (by the
// kinds table, config/component_tables.hpp). Inserts every default into
// `root`, whose text becomes PipelineConfig::resolved_toml. `file` names the
// pipeline file in messages; relative paths are taken from its directory.
// Throws LocatedError (file:line:column + suggestion) or PluginError.
PipelineConfig resolve_pipeline(toml::table& root, const std::string& file, const Registry& registry);

// [plugins] paths, relative ones taken from the directory of `file`.
std::vector<std::string> plugin_paths_of(const toml::table& root, const std::string& file);

}  // namespace softservo::host
