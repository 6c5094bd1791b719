// The registry of every component the host can make, gathered from plugin
// libraries found on the search path (docs/architecture.md §3).
#pragma once

#include "softservo/component.hpp"
#include "softservo/version.hpp"

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace softservo::host {

class LoadedLibrary;  // a loaded .so; kept alive by every object it made

struct RegisteredComponent {
  // First member, so destroyed last: `info` holds code (the factory) and
  // data that live in the library.
  std::shared_ptr<LoadedLibrary> library;
  ComponentInfo info;
  std::string library_path;
  PluginDescriptor descriptor;
};

struct LoadFailure {
  std::string path;
  std::string reason;  // one line
  std::string message() const { return path + ": " + reason; }
};

// The directories searched, in order: --plugin-path, SOFTSERVO_PLUGIN_PATH,
// the config's [plugins] paths, then the build tree / install prefix
// (<dir of the executable>/../lib/softservo/plugins). Colon-separated lists
// are split. A component name found in an earlier directory shadows later
// ones.
std::vector<std::string> plugin_search_path(const std::vector<std::string>& cli_paths,
                                            const std::vector<std::string>& config_paths);
std::string default_plugin_dir();

class Registry {
 public:
  Registry();
  ~Registry();
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;

  // Loads every *.so in `dir` (sorted by name). Failures are recorded, never thrown.
  void add_directory(const std::string& dir);
  // Loads one library. Checks its descriptor from the file first, then
  // loads it and reads its component list. Returns the failure, if any.
  std::optional<LoadFailure> add_library(const std::string& path);

  const std::vector<LoadFailure>& failures() const { return failures_; }
  const std::vector<RegisteredComponent>& components() const { return components_; }

  const RegisteredComponent* find(std::string_view name) const;
  // Like find(), but throws PluginError with a "did you mean" when absent or
  // of another kind, and names load failures that might explain it.
  const RegisteredComponent& get(std::string_view name, std::optional<Kind> kind = std::nullopt) const;

  // Makes an instance. The returned object keeps its library loaded, and
  // `keep_alive` (the pipeline's world, which ctx.world points into) until
  // the object itself is gone: a component may use its world up to and in
  // its destructor, however long someone holds it. A factory that throws is
  // reported as PluginError naming the component and the library
  // (ConfigError passes through untouched, for file:line:col).
  std::shared_ptr<Component> create(const RegisteredComponent& c, const Context& ctx,
                                    std::shared_ptr<const void> keep_alive = nullptr) const;

  template <class T>
  std::shared_ptr<T> create_as(const RegisteredComponent& c, const Context& ctx,
                               std::shared_ptr<const void> keep_alive = nullptr) const {
    auto obj = create(c, ctx, std::move(keep_alive));
    auto typed = std::dynamic_pointer_cast<T>(obj);
    if (!typed) throw PluginError(c.info.name + ": factory made an object of the wrong kind");
    return typed;
  }

 private:
  std::optional<LoadFailure> failed(const std::string& path, std::string reason);
  std::optional<LoadFailure> load_checked(const std::string& path_in, const std::string& path,
                                          const PluginDescriptor& d);

  std::vector<RegisteredComponent> components_;
  std::vector<LoadFailure> failures_;
  std::vector<std::string> loaded_paths_;
};

}  // namespace softservo::host
