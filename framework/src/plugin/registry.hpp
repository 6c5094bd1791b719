// The registry of every component the host can make, gathered from plugin
// libraries found on the search path (docs/architecture.md §3).
//
// Adding a library scans it in a child process (plugin/load_probe.hpp) and
// keeps its index: the names and kinds of its components. The library is
// loaded into this process only when one of its components is asked for
// (find, get) or every component is (components), so a run loads only the
// libraries its pipeline uses.
#pragma once

#include "softservo/component.hpp"
#include "softservo/version.hpp"

#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace softservo::host {

class LoadedLibrary;   // a loaded .so; kept alive by every object it made
struct OpenedLibrary;  // a loaded .so with its component list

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

  // Adds every *.so in `dir` (sorted by name). Failures are recorded, never thrown.
  void add_directory(const std::string& dir);
  // Adds one library: checks its descriptor from the file, then scans it in
  // a child (or takes the cached scan) for its component index. Returns the
  // failure, if any. With SOFTSERVO_PLUGIN_PROBE=off the library is loaded
  // here and now instead.
  std::optional<LoadFailure> add_library(const std::string& path);

  // Every library that was refused, with its reason. (A library the child
  // scanned but this process could not load is added when it is tried.)
  std::vector<LoadFailure> failures() const;
  // Every component, in the order of the search path: loads every library
  // not loaded yet. For listings; a pipeline asks by name.
  const std::deque<RegisteredComponent>& components() const;
  // The libraries loaded into this process so far (canonical paths).
  std::vector<std::string> loaded_libraries() const;

  // The component of that name, its library loaded if need be; nullptr when
  // no library has one (or its library failed to load: see failures()).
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
  // A library whose descriptor checked out and whose child scan (if any) lived.
  struct Library {
    std::string path_in, path;
    PluginDescriptor descriptor;
    mutable bool loaded = false;  // into this process, by a const lookup
  };
  struct Indexed {
    std::string name;
    Kind kind;
    std::size_t library;  // into libraries_: the first library on the path to have that name
  };

  std::optional<LoadFailure> failed(const std::string& path, std::string reason) const;
  // Loads libraries_[lib] into this process (once) and registers the
  // components the index gave it.
  void load(std::size_t lib) const;
  void register_components(std::size_t lib, const OpenedLibrary& opened) const;
  const Indexed* indexed(std::string_view name) const;
  const RegisteredComponent* find_locked(std::string_view name) const;

  // The index is fixed when a library is added; loading (a cache of the
  // index's libraries, in this process) happens in const lookups.
  std::vector<Library> libraries_;
  std::vector<Indexed> index_;
  mutable std::deque<RegisteredComponent> components_;  // a deque: what find() returned stays put
  mutable std::vector<LoadFailure> failures_;
  mutable std::recursive_mutex mutex_;
};

}  // namespace softservo::host
