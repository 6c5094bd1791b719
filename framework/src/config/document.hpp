// A pipeline file as parsed TOML, with --set overrides applied
// (config/override.hpp), before and after validation against the components
// it names (config/resolve.hpp).
#pragma once

#include "config/pipeline_config.hpp"

#include <memory>
#include <string>
#include <vector>

namespace softservo::host {

class Registry;

class ConfigDocument {
 public:
  // Parses `path` and applies each override "KEY=VALUE" in order (VALUE is a
  // TOML value; a bare word that is not valid TOML is taken as a string).
  // Throws LocatedError on a syntax error or a bad override.
  static ConfigDocument load(const std::string& path, const std::vector<std::string>& overrides = {});
  // Same, from text (for tests and tools); `name` stands for the file name.
  static ConfigDocument parse(const std::string& text, const std::string& name,
                              const std::vector<std::string>& overrides = {});

  ConfigDocument(ConfigDocument&&) noexcept;
  ConfigDocument& operator=(ConfigDocument&&) noexcept;
  ~ConfigDocument();

  // Appends one table to the array of tables `array` (created when absent),
  // after the file's own: a command-line shorthand such as `run --video
  // FILE`, which stands for an [[observers]] table. Each entry of `keys` is
  // KEY=VALUE, VALUE a TOML value; errors in them are located at `origin`
  // (the option as typed, e.g. "--video out.avi"). Throws LocatedError.
  void append_table(const std::string& array, const std::vector<std::string>& keys, const std::string& origin);

  // [plugins] paths, read before the registry is built (they extend its search path).
  std::vector<std::string> plugin_paths() const;

  // Validates every table against the declared parameters of the component
  // it names (and the host's own tables), fills defaults, and returns the
  // resolved pipeline. Throws LocatedError (file:line:column + suggestion)
  // or PluginError. Dimension checks that need the components built happen
  // in Pipeline.
  PipelineConfig resolve(const Registry& registry);

 private:
  struct Impl;
  explicit ConfigDocument(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace softservo::host
