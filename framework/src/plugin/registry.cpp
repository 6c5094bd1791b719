#include "plugin/registry.hpp"

#include "plugin/elf_descriptor.hpp"
#include "plugin/load_probe.hpp"
#include "softservo/error.hpp"
#include "softservo/plugin.hpp"
#include "util/suggest.hpp"

#define BOOST_DLL_USE_STD_FS 1
#include <boost/dll/shared_library.hpp>

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

namespace softservo::host {

namespace fs = std::filesystem;

class LoadedLibrary {
 public:
  boost::dll::shared_library lib;
};

namespace {

void split_into(const std::string& list, std::vector<std::string>& out) {
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t end = std::min(list.find(':', start), list.size());
    if (end > start) out.push_back(list.substr(start, end - start));
    start = end + 1;
  }
}

}  // namespace

std::string default_plugin_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path dir = exe.parent_path().parent_path() / "lib" / "softservo" / "plugins";
    if (fs::is_directory(dir, ec)) return dir.string();
  }
#ifdef SOFTSERVO_BUILD_PLUGIN_DIR
  return SOFTSERVO_BUILD_PLUGIN_DIR;
#else
  return {};
#endif
}

std::vector<std::string> plugin_search_path(const std::vector<std::string>& cli_paths,
                                            const std::vector<std::string>& config_paths) {
  std::vector<std::string> dirs;
  for (const auto& p : cli_paths) split_into(p, dirs);
  if (const char* env = std::getenv("SOFTSERVO_PLUGIN_PATH")) split_into(env, dirs);
  for (const auto& p : config_paths) split_into(p, dirs);
  if (auto d = default_plugin_dir(); !d.empty()) dirs.push_back(d);
  std::vector<std::string> unique;
  for (auto& d : dirs)
    if (std::find(unique.begin(), unique.end(), d) == unique.end()) unique.push_back(d);
  return unique;
}

Registry::Registry() = default;
Registry::~Registry() = default;

void Registry::add_directory(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    failures_.push_back({dir, "plugin directory does not exist"});
    return;
  }
  // Every *.so entry is looked at, so that one that is not a regular file (a
  // directory, a FIFO, a link to a device) is named among the skipped.
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.path().extension() == ".so") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) add_library(f);
}

std::optional<LoadFailure> Registry::failed(const std::string& path, std::string reason) {
  failures_.push_back({path, std::move(reason)});
  return failures_.back();
}

std::optional<LoadFailure> Registry::add_library(const std::string& path_in) {
  std::error_code ec;
  const std::string path = fs::weakly_canonical(path_in, ec).string();
  if (std::find(loaded_paths_.begin(), loaded_paths_.end(), path) != loaded_paths_.end()) return std::nullopt;
  auto fail = [&](std::string reason) { return failed(path_in, std::move(reason)); };
  if (!fs::exists(path_in, ec)) return fail("no such file");

  // Rule 1: the descriptor is read from the file and checked before loading.
  auto desc = read_descriptor(path);
  if (auto* why = std::get_if<std::string>(&desc)) return fail(*why);
  const PluginDescriptor d = std::get<PluginDescriptor>(desc);
  if (auto why = check_descriptor(d); !why.empty()) return fail(why);

  // Rule 2: nothing the library does may take the host down. It is loaded
  // here only after a child process loaded it and lived (plugin/load_probe.hpp).
  // The child also reads every description the host would print, so a
  // corrupt list crashes there, not here.
  const ProbeVerdict verdict = probe_library(path, [&] {
    Registry scratch;
    scratch.load_checked(path_in, path, d);
    std::size_t touched = 0;
    for (const auto& c : scratch.components()) {
      touched += c.info.name.size() + c.info.version.size() + c.info.description.size() + c.info.traits.size();
      for (const auto& p : c.info.params) touched += p.name().size() + p.doc().size() + p.describe_range().size();
    }
    asm volatile("" : : "g"(touched) : "memory");  // keeps the reads
  });
  if (!verdict.safe) return fail(verdict.reason);
  return load_checked(path_in, path, d);
}

// The library's descriptor has been checked: load it and register its components.
std::optional<LoadFailure> Registry::load_checked(const std::string& path_in, const std::string& path,
                                                  const PluginDescriptor& d) {
  auto fail = [&](std::string reason) { return failed(path_in, std::move(reason)); };
  auto lib = std::make_shared<LoadedLibrary>();
  boost::dll::fs::error_code lec;
  lib->lib.load(path, lec, boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
  if (lec || !lib->lib.is_loaded()) {
    const char* detail = dlerror();
    return fail("cannot load: " + printable_line(detail ? detail : lec.message()));
  }
  if (!lib->lib.has("softservo_plugin_components"))
    return fail("descriptor present but no softservo_plugin_components() (built without SOFTSERVO_PLUGIN?)");
  const ComponentList* list = nullptr;
  try {
    list = lib->lib.get<const ComponentList*()>("softservo_plugin_components")();
  } catch (const std::exception& e) {
    return fail(std::string("listing its components threw: ") + e.what());
  } catch (...) {
    return fail("listing its components threw an unknown exception");
  }
  if (!list || list->empty()) return fail("exports no components");

  loaded_paths_.push_back(path);
  for (const auto& info : *list) {
    if (info.name.empty() || !info.make) {
      failures_.push_back({path_in, "a component without a name or factory was skipped"});
      continue;
    }
    if (find(info.name)) continue;  // an earlier directory shadows this one
    components_.push_back({lib, info, path, d});
  }
  return std::nullopt;
}

const RegisteredComponent* Registry::find(std::string_view name) const {
  for (const auto& c : components_)
    if (c.info.name == name) return &c;
  return nullptr;
}

const RegisteredComponent& Registry::get(std::string_view name, std::optional<Kind> kind) const {
  std::vector<std::string> names;
  for (const auto& c : components_)
    if (!kind || c.info.kind == *kind) names.push_back(c.info.name);
  const RegisteredComponent* c = find(name);
  if (c && (!kind || c->info.kind == *kind)) return *c;
  std::string msg;
  if (c)
    msg = "'" + std::string(name) + "' is a " + to_string(c->info.kind) + ", not a " + to_string(*kind);
  else
    msg = std::string("unknown ") + (kind ? to_string(*kind) : "component") + " '" + std::string(name) + "'";
  msg += did_you_mean(name, names);
  if (!c) {
    std::string known;
    for (auto& n : names) known += (known.empty() ? "" : ", ") + n;
    msg += " (known: " + (known.empty() ? std::string("none") : known) + ")";
    for (const auto& f : failures_) msg += "\n  note: a library failed to load: " + f.message();
  }
  throw PluginError(msg);
}

std::shared_ptr<Component> Registry::create(const RegisteredComponent& c, const Context& ctx,
                                            std::shared_ptr<const void> keep_alive) const {
  std::unique_ptr<Component> obj;
  try {
    obj = c.info.make(ctx);
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    throw PluginError(c.info.name + " (" + c.library_path + "): construction failed: " + e.what());
  } catch (...) {
    throw PluginError(c.info.name + " (" + c.library_path + "): construction threw an unknown exception");
  }
  if (!obj) throw PluginError(c.info.name + " (" + c.library_path + "): factory returned nothing");
  // Members are destroyed in reverse order: the object, then what it uses,
  // then its library.
  struct Holder {
    std::shared_ptr<LoadedLibrary> library;
    std::shared_ptr<const void> keep_alive;
    std::unique_ptr<Component> object;
  };
  auto holder = std::make_shared<Holder>(Holder{c.library, std::move(keep_alive), std::move(obj)});
  return std::shared_ptr<Component>(holder, holder->object.get());
}

}  // namespace softservo::host
