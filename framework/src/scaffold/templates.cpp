#include "scaffold/templates.hpp"

#include "scaffold/embedded_files.hpp"
#include "softservo/kinds.hpp"

#include <utility>

namespace softservo::host::scaffold {

namespace {

constexpr std::string_view kCommon = "common";

// The embedded files directly under templates/<folder>/.
std::vector<TemplateFile> folder(std::string_view name) {
  std::vector<TemplateFile> out;
  for (std::size_t i = 0; i < kEmbeddedFileCount; ++i) {
    const std::string_view path = kEmbeddedFiles[i].path;
    if (path.size() <= name.size() + 1 || path.substr(0, name.size()) != name || path[name.size()] != '/') continue;
    out.push_back({std::string(path.substr(name.size() + 1)),
                   std::string(reinterpret_cast<const char*>(kEmbeddedFiles[i].data), kEmbeddedFiles[i].size)});
  }
  return out;
}

}  // namespace

std::vector<std::string> kinds() {
  std::vector<std::string> out;
  for (const KindRow& row : kKinds)
    if (row.scaffold) out.emplace_back(row.name);
  return out;
}

std::vector<TemplateFile> files(std::string_view kind) {
  const KindRow* row = find_kind(kind);
  if (!row || !row->scaffold) return {};
  std::vector<TemplateFile> own = folder(row->name);
  if (own.empty()) return {};
  std::vector<TemplateFile> out = folder(kCommon);
  for (auto& f : own) out.push_back(std::move(f));
  return out;
}

std::string substitute(std::string text, const std::string& name, const std::string& cls, const std::string& kind) {
  const std::pair<std::string, std::string> placeholders[] = {{"@NAME@", name}, {"@CLASS@", cls}, {"@KIND@", kind}};
  for (const auto& [key, value] : placeholders)
    for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + value.size()))
      text.replace(at, key.size(), value);
  return text;
}

}  // namespace softservo::host::scaffold
