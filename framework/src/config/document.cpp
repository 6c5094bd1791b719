#include "config/document.hpp"

#include "config/key_depth.hpp"
#include "config/override.hpp"
#include "config/resolve.hpp"
#include "util/checked_file.hpp"

#include <toml++/toml.h>

namespace softservo::host {

struct ConfigDocument::Impl {
  toml::table root;
  std::string path;
};

ConfigDocument::ConfigDocument(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ConfigDocument::ConfigDocument(ConfigDocument&&) noexcept = default;
ConfigDocument& ConfigDocument::operator=(ConfigDocument&&) noexcept = default;
ConfigDocument::~ConfigDocument() = default;

ConfigDocument ConfigDocument::parse(const std::string& text, const std::string& name,
                                     const std::vector<std::string>& overrides) {
  auto impl = std::make_unique<Impl>();
  impl->path = name;
  check_key_depth(text, name);
  try {
    impl->root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw LocatedError(SourceLoc{name, static_cast<int>(b.line), static_cast<int>(b.column)},
                       "syntax error: " + std::string(e.description()));
  }
  for (const auto& o : overrides) apply_override(impl->root, o);
  return ConfigDocument(std::move(impl));
}

ConfigDocument ConfigDocument::load(const std::string& path, const std::vector<std::string>& overrides) {
  ReadResult r = try_read_regular_file(path, kMaxPipelineFileBytes, "a pipeline file");
  if (!r.reason.empty()) throw LocatedError(SourceLoc{path, 0, 0}, "cannot read the pipeline file: " + r.reason);
  return parse(r.text, path, overrides);
}

void ConfigDocument::append_table(const std::string& array, const std::vector<std::string>& keys,
                                  const std::string& origin) {
  toml::table table;
  for (const auto& kv : keys) {
    const std::size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw LocatedError(SourceLoc{origin, 0, 0}, "not KEY=VALUE: " + kv);
    toml::table parsed;
    try {
      parsed = toml::parse(kv.substr(0, eq) + " = " + kv.substr(eq + 1), origin);
    } catch (const toml::parse_error& e) {
      throw LocatedError(SourceLoc{origin, 0, 0}, "syntax error in " + kv + ": " + std::string(e.description()));
    }
    // Moved, not copied: the values keep `origin` as where they are written.
    for (auto&& entry : parsed) {
      const toml::key& key = entry.first;  // named, not a structured binding: lambdas capture it
      std::move(entry.second).visit([&](auto&& value) {
        table.insert_or_assign(key, std::forward<decltype(value)>(value));
      });
    }
  }
  toml::node* existing = impl_->root.get(array);
  if (!existing) existing = impl_->root.insert(array, toml::array{}).first->second.as_array();
  toml::array* tables = existing ? existing->as_array() : nullptr;
  if (!tables)
    throw LocatedError(SourceLoc{origin, 0, 0}, "'" + array + "' in the pipeline file is not [[" + array + "]]");
  tables->push_back(std::move(table));
}

std::vector<std::string> ConfigDocument::plugin_paths() const { return plugin_paths_of(impl_->root, impl_->path); }

PipelineConfig ConfigDocument::resolve(const Registry& registry) {
  return resolve_pipeline(impl_->root, impl_->path, registry);
}

}  // namespace softservo::host
