// `softservo plugins` and `softservo inspect NAME` (after gst-inspect), as
// text or as JSON: both from the library's descriptions (softservo/host.hpp),
// which the Python package returns too.
#include "api/describe.hpp"
#include "cli/commands.hpp"
#include "config/component_tables.hpp"
#include "softservo/host.hpp"
#include "util/messages.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <iostream>

namespace softservo::host {

namespace {

std::string type_text(const ParameterDescription& p) {
  std::string type = p.type;
  if (p.size >= 0) type += fmt::format(" (size {})", p.size);
  if (p.scalar_ok) type += " or float";
  return type;
}

void print_params(const std::vector<ParameterDescription>& params) {
  if (params.empty()) {
    std::cout << "  (no parameters)\n";
    return;
  }
  for (const auto& p : params) {
    const std::string def = p.value ? *p.value : "(" + p.presence + ")";
    std::cout << fmt::format("  {}\n", p.name);
    std::cout << fmt::format("      {}\n", p.doc);
    std::cout << fmt::format("      type: {:<22} default: {}\n", type_text(p), def);
    std::cout << fmt::format("      range: {:<21} unit: {}\n", p.range, p.unit.empty() ? "-" : p.unit);
  }
}

void print_component(const ComponentDescription& c) {
  std::cout << fmt::format("{} — {}\n\n", c.name, c.description);
  std::cout << fmt::format("  kind:        {}\n  version:     {}\n  library:     {} ({})\n", c.kind, c.version,
                           c.library, c.library_path);
  std::cout << fmt::format("  built with:  SDK {}, ABI {}.{}, {}\n", c.sdk_version, c.abi_major, c.api_minor,
                           c.compiler);
  if (!c.traits.empty()) std::cout << "  traits:      " << fmt::format("{}", fmt::join(c.traits, ", ")) << "\n";
  std::cout << "\nParameters:\n";
  print_params(c.parameters);
  // The host's own keys of the kind's table ([[features]] points and target).
  if (!c.host_keys.empty()) {
    const auto* row = find_kind(c.kind);
    std::cout << "\nKeys every " << (row ? table_header(*row) : c.kind) << " table has (read by the host):\n";
    print_params(c.host_keys);
  }
}

}  // namespace

int plugins_command(const CommonOptions& common, bool json) {
  const softservo::Host host(HostOptions{common.plugin_paths});
  const auto components = host.plugins();
  // A skipped library is a warning, not a failed listing.
  for (const auto& w : host.warnings()) print_warning(w);
  if (json) {
    std::cout << to_json(components);
    return kExitOk;
  }
  for (const auto& c : components)
    std::cout << fmt::format("{:<11} {:<20} {:<8} {}\n", c.kind, c.name, c.version, c.description);
  return kExitOk;
}

int inspect_command(const CommonOptions& common, const std::string& name, bool json) {
  const softservo::Host host(HostOptions{common.plugin_paths});
  ComponentDescription c;
  try {
    c = host.inspect(name);
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitUsage;
  }
  if (json) {
    std::cout << to_json(c);
  } else if (c.kind == "table") {
    std::cout << host_table_heading(c.name) << " — " << c.description << "\n\nParameters:\n";
    print_params(c.parameters);
  } else {
    print_component(c);
  }
  return kExitOk;
}

}  // namespace softservo::host
