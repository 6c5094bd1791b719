#include "plugin/registry.hpp"

#include "plugin/elf_descriptor.hpp"
#include "plugin/library_index.hpp"
#include "plugin/load_probe.hpp"
#include "softservo/error.hpp"
#include "softservo/plugin.hpp"
#include "util/library_dir.hpp"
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
  // Next to libsoftservo-host (lib/softservo/plugins), whichever program
  // loaded it; then next to an executable the host is linked into.
  if (const std::string lib = host_code_dir(); !lib.empty()) {
    const fs::path dir = fs::path(lib) / "softservo" / "plugins";
    if (fs::is_directory(dir, ec)) return dir.string();
  }
  if (const std::string exe = executable_dir(); !exe.empty()) {
    const fs::path dir = fs::path(exe).parent_path() / "lib" / "softservo" / "plugins";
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
  std::lock_guard lock(mutex_);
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

std::optional<LoadFailure> Registry::failed(const std::string& path, std::string reason) const {
  failures_.push_back({path, std::move(reason)});
  return failures_.back();
}

struct OpenedLibrary {
  std::shared_ptr<LoadedLibrary> lib;
  const ComponentList* list = nullptr;
  std::optional<std::string> refused;  // one line; then lib and list are unset
};

namespace {

// Loads the library at `path` (its descriptor checked) and reads its component list.
OpenedLibrary open_library(const std::string& path) {
  OpenedLibrary out;
  auto lib = std::make_shared<LoadedLibrary>();
  boost::dll::fs::error_code lec;
  lib->lib.load(path, lec, boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
  if (lec || !lib->lib.is_loaded()) {
    const char* detail = dlerror();
    out.refused = "cannot load: " + printable_line(detail ? detail : lec.message());
    return out;
  }
  if (!lib->lib.has("softservo_plugin_components")) {
    out.refused = "descriptor present but no softservo_plugin_components() (built without SOFTSERVO_PLUGIN?)";
    return out;
  }
  const ComponentList* list = nullptr;
  try {
    list = lib->lib.get<const ComponentList*()>("softservo_plugin_components")();
  } catch (const std::exception& e) {
    out.refused = printable_line(std::string("listing its components threw: ") + e.what());
    return out;
  } catch (...) {
    out.refused = "listing its components threw an unknown exception";
    return out;
  }
  if (!list || list->empty()) {
    out.refused = "exports no components";
    return out;
  }
  out.lib = std::move(lib);
  out.list = list;
  return out;
}

// Why the host cannot use a component it was given, or empty: a component
// needs a name, a factory and a kind of this host's kinds table (a value
// beyond it comes from a corrupt list, or a newer SDK's kind).
std::string unusable(const ComponentInfo& info) {
  if (info.name.empty() || !info.make) return "a component without a name or factory was skipped";
  if (!find_kind(info.kind))
    return "component '" + info.name + "' is of kind " + std::to_string(static_cast<int>(info.kind)) +
           ", which this host does not know; skipped";
  return {};
}
bool usable(const ComponentInfo& info) { return unusable(info).empty(); }

// The index of an opened library. Every description the host would print is
// read, so that a corrupt list crashes the scanner child, not the host.
LibraryIndex index_of(const OpenedLibrary& opened) {
  LibraryIndex index;
  if (opened.refused) {
    index.refused = opened.refused;
    return index;
  }
  std::size_t touched = 0;
  for (const auto& c : *opened.list) {
    if (const std::string why = unusable(c); !why.empty()) {
      index.skipped.push_back(why);
      continue;
    }
    touched += c.name.size() + c.version.size() + c.description.size() + c.traits.size();
    for (const auto& p : c.params) touched += p.name().size() + p.doc().size() + p.describe_range().size();
    index.components.push_back({c.name, c.kind});
  }
  asm volatile("" : : "g"(touched) : "memory");  // keeps the reads
  return index;
}

}  // namespace

std::optional<LoadFailure> Registry::add_library(const std::string& path_in) {
  std::lock_guard lock(mutex_);
  std::error_code ec;
  const std::string path = fs::weakly_canonical(path_in, ec).string();
  for (const auto& l : libraries_)
    if (l.path == path) return std::nullopt;
  auto fail = [&](std::string reason) { return failed(path_in, std::move(reason)); };
  if (!fs::exists(path_in, ec)) return fail("no such file");

  // Rule 1: the descriptor is read from the file and checked before loading.
  auto desc = read_descriptor(path);
  if (auto* why = std::get_if<std::string>(&desc)) return fail(*why);
  const PluginDescriptor d = std::get<PluginDescriptor>(desc);
  if (auto why = check_descriptor(d); !why.empty()) return fail(why);

  // Rule 2: nothing the library does may take the host down. A child
  // process loads it first and, if it lives, tells what it holds
  // (plugin/load_probe.hpp); rule 3: this process loads it only when asked
  // for one of its components.
  LibraryIndex index;
  std::optional<OpenedLibrary> opened;
  if (probing_enabled()) {
    // The child keeps the library open to its exit, so that what it does at
    // unload runs where the child's exit catches it.
    std::optional<OpenedLibrary> kept;
    const ProbeVerdict verdict = probe_library(
        path, [&] { return encode_index(index_of(kept.emplace(open_library(path)))); },
        [](const std::string& findings) { return decode_index(findings).has_value(); });
    if (!verdict.safe) return fail(verdict.reason);
    auto decoded = decode_index(verdict.findings);
    if (!decoded) return fail("its scan reported nothing readable");
    index = std::move(*decoded);
  } else {
    opened = open_library(path);
    index = index_of(*opened);
  }
  for (const auto& why : index.skipped) failures_.push_back({path_in, why});
  if (index.refused) return fail(*index.refused);

  libraries_.push_back({path_in, path, d});
  for (const auto& c : index.components)
    if (!indexed(c.name)) index_.push_back({c.name, c.kind, libraries_.size() - 1});  // earlier directories shadow
  if (opened) register_components(libraries_.size() - 1, *opened);
  return std::nullopt;
}

void Registry::load(std::size_t lib) const {
  const Library& l = libraries_[lib];
  if (l.loaded) return;
  l.loaded = true;  // tried once: a failure is recorded, not retried
  const OpenedLibrary opened = open_library(l.path);
  if (opened.refused) {
    failed(l.path_in, *opened.refused);
    return;
  }
  register_components(lib, opened);
}

void Registry::register_components(std::size_t lib, const OpenedLibrary& opened) const {
  const Library& l = libraries_[lib];
  l.loaded = true;
  for (const auto& info : *opened.list) {
    const Indexed* owner = usable(info) ? indexed(info.name) : nullptr;
    if (owner && owner->library == lib) components_.push_back({opened.lib, info, l.path, l.descriptor});
  }
}

const Registry::Indexed* Registry::indexed(std::string_view name) const {
  for (const auto& e : index_)
    if (e.name == name) return &e;
  return nullptr;
}

const RegisteredComponent* Registry::find_locked(std::string_view name) const {
  const Indexed* e = indexed(name);
  if (!e) return nullptr;
  load(e->library);
  for (const auto& c : components_)
    if (c.info.name == name) return &c;
  return nullptr;
}

const RegisteredComponent* Registry::find(std::string_view name) const {
  std::lock_guard lock(mutex_);
  return find_locked(name);
}

const std::deque<RegisteredComponent>& Registry::components() const {
  std::lock_guard lock(mutex_);
  for (std::size_t i = 0; i < libraries_.size(); ++i) load(i);
  return components_;
}

std::vector<LoadFailure> Registry::failures() const {
  std::lock_guard lock(mutex_);
  return failures_;
}

std::vector<std::string> Registry::loaded_libraries() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> out;
  for (const auto& l : libraries_)
    if (l.loaded) out.push_back(l.path);
  return out;
}

const RegisteredComponent& Registry::get(std::string_view name, std::optional<Kind> kind) const {
  std::lock_guard lock(mutex_);
  // The kind is known from the index: a component of another kind is not loaded.
  const Indexed* e = indexed(name);
  const bool other_kind = e && kind && e->kind != *kind;
  const RegisteredComponent* c = other_kind ? nullptr : find_locked(name);
  if (c && (!kind || c->info.kind == *kind)) return *c;
  // Not found: the names a suggestion may come from (never the name
  // itself: "did you mean 'phantom'?" for 'phantom' helps no one).
  std::vector<std::string> names;
  for (const auto& i : index_)
    if ((!kind || i.kind == *kind) && i.name != name) names.push_back(i.name);
  std::string msg;
  if (e && !other_kind)
    // The index (a probe's findings) named it, its library did not make it
    // when loaded: a stale or tampered cache, or a library that lists
    // components it does not export.
    msg = std::string("unknown ") + (kind ? to_string(*kind) : "component") + " '" + std::string(name) +
          "': " + libraries_[e->library].path + " listed it but did not provide it when loaded";
  else if (other_kind)
    msg = "'" + std::string(name) + "' is " + with_article(to_string(e->kind)) + ", not " +
          with_article(to_string(*kind));
  else
    msg = std::string("unknown ") + (kind ? to_string(*kind) : "component") + " '" + std::string(name) + "'";
  msg += did_you_mean(name, names);
  if (!other_kind) {
    std::string known;
    for (auto& n : names) known += (known.empty() ? "" : ", ") + n;
    msg += " (known: " + (known.empty() ? std::string("none") : known) + ")";
    for (const auto& f : failures_) msg += "\n  note: a library failed to load: " + f.message();
  }
  throw PluginError(msg);
}

std::shared_ptr<Component> Registry::create(const RegisteredComponent& c, const Context& ctx,
                                            std::shared_ptr<const void> keep_alive) const {
  // Every component gets its log channel named after its table and itself.
  Context named = ctx;
  named.log = Logger(ctx.instance, c.info.name);
  std::unique_ptr<Component> obj;
  try {
    obj = c.info.make(named);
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
