// Shared steps of the subcommands: build the registry, load and resolve a
// pipeline file.
#pragma once

#include "cli/commands.hpp"
#include "config/document.hpp"
#include "plugin/registry.hpp"

#include <functional>
#include <memory>

namespace softservo::host {

// Loads every library on the search path. Libraries that fail are reported
// on stderr as warnings when `warn` (they are not fatal until a pipeline
// needs one of their components).
std::unique_ptr<Registry> load_registry(const CommonOptions& common, const std::vector<std::string>& config_paths,
                                        bool warn);

struct LoadedPipeline {
  std::unique_ptr<Registry> registry;
  PipelineConfig config;
};
// Parses, applies overrides, lets `edit` change the document (append the
// tables command-line options stand for), loads plugins (with the config's
// [plugins] paths) and resolves; prints the config's warnings (deprecated
// key names) to stderr unless told not to (a second load of the same file).
// Throws LocatedError / PluginError.
LoadedPipeline load_pipeline(const CommonOptions& common, const std::string& path,
                             const std::vector<std::string>& overrides, bool print_warnings = true,
                             const std::function<void(ConfigDocument&)>& edit = nullptr);

}  // namespace softservo::host
