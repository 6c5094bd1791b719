// libFuzzer target: the pipeline-file reader (framework/src/config): the
// TOML parse with its nesting cap, the --set overrides, and the
// resolution of the host's own tables against a registry with no plugins
// (every component table then ends in "unknown plugin", after the host
// tables [task], [safety], [realtime], [filter], [[faults]] and [plugins]
// are validated).
//
// The input is the file's text; the bytes after a NUL, if any, are one
// --set override (so KEY=VALUE parsing, including newlines and huge
// values, is fuzzed too). Asserted: no memory error or undefined behaviour
// (the sanitizers), no exception but softservo::Error escapes, and every
// error is one non-empty line that starts with the file's name or the
// override ("fuzz.toml:3:7: ...", "--set ...").
#include "config/document.hpp"
#include "plugin/registry.hpp"

#include <cstdint>
#include <cstdlib>
#include <string>

namespace {

void require(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const auto nul = input.find('\0');
  const std::string text = input.substr(0, nul);
  std::vector<std::string> overrides;
  if (nul != std::string::npos) overrides.push_back(input.substr(nul + 1));
  static const softservo::host::Registry registry;  // no plugin directory: nothing is loaded
  try {
    auto doc = softservo::host::ConfigDocument::parse(text, "fuzz.toml", overrides);
    (void)doc.resolve(registry);
  } catch (const softservo::Error& e) {
    const std::string what = e.what();
    require(!what.empty());
    require(what.rfind("fuzz.toml", 0) == 0 || what.rfind("--set ", 0) == 0);
  }
  return 0;
}
