#include "cli/load.hpp"

#include "util/messages.hpp"

namespace softservo::host {

std::unique_ptr<Registry> load_registry(const CommonOptions& common, const std::vector<std::string>& config_paths,
                                        bool warn) {
  auto registry = std::make_unique<Registry>();
  for (const auto& dir : plugin_search_path(common.plugin_paths, config_paths)) registry->add_directory(dir);
  if (warn)
    for (const auto& f : registry->failures()) print_warning("skipped " + f.message());
  return registry;
}

LoadedPipeline load_pipeline(const CommonOptions& common, const std::string& path,
                             const std::vector<std::string>& overrides, bool print_warnings,
                             const std::function<void(ConfigDocument&)>& edit) {
  ConfigDocument doc = ConfigDocument::load(path, overrides);
  if (edit) edit(doc);
  LoadedPipeline out;
  out.registry = load_registry(common, doc.plugin_paths(), false);
  out.config = doc.resolve(*out.registry);
  if (print_warnings)
    for (const auto& w : out.config.warnings) print_line(w);
  return out;
}

}  // namespace softservo::host
