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

std::vector<std::string> ConfigDocument::plugin_paths() const { return plugin_paths_of(impl_->root, impl_->path); }

PipelineConfig ConfigDocument::resolve(const Registry& registry) {
  return resolve_pipeline(impl_->root, impl_->path, registry);
}

}  // namespace softservo::host
