// `softservo plugins` and `softservo inspect NAME` (after gst-inspect).
#include "cli/commands.hpp"
#include "cli/load.hpp"
#include "config/component_tables.hpp"
#include "config/host_tables.hpp"
#include "util/messages.hpp"
#include "util/suggest.hpp"

#include <fmt/format.h>

#include <iostream>

namespace softservo::host {

namespace {

void print_params(const std::vector<ParamSpec>& params) {
  if (params.empty()) {
    std::cout << "  (no parameters)\n";
    return;
  }
  for (const auto& p : params) {
    if (p.is_alias()) continue;  // a former name: accepted with a warning, not documented
    std::string def;
    switch (p.presence()) {
      case ParamSpec::Presence::Defaulted:
        def = to_string(*p.default_value());
        break;
      case ParamSpec::Presence::Required:
        def = "(required)";
        break;
      case ParamSpec::Presence::Optional:
        def = "(optional)";
        break;
    }
    std::string type = to_string(p.type());
    if (p.size() >= 0) type += fmt::format(" (size {})", p.size());
    if (p.scalar_ok()) type += " or float";
    std::cout << fmt::format("  {}\n", p.name());
    std::cout << fmt::format("      {}\n", p.doc());
    std::cout << fmt::format("      type: {:<22} default: {}\n", type, def);
    std::cout << fmt::format("      range: {:<21} unit: {}\n", p.describe_range(), p.unit().empty() ? "-" : p.unit());
  }
}

}  // namespace

int plugins_command(const CommonOptions& common) {
  auto registry = load_registry(common, {}, true);
  for (const auto& c : registry->components())
    std::cout << fmt::format("{:<11} {:<20} {:<8} {}\n", to_string(c.info.kind), c.info.name, c.info.version,
                             c.info.description);
  // A skipped library is a warning (named above), not a failed listing.
  return kExitOk;
}

int inspect_command(const CommonOptions& common, const std::string& name) {
  const std::vector<std::pair<std::string, const std::vector<ParamSpec>*>> host_tables{
      {"task", &task_params()},         {"safety", &safety_params()}, {"plugins", &plugins_params()},
      {"realtime", &realtime_params()}, {"faults", &fault_params()},  {"filter", &filter_params()}};
  for (const auto& [table, specs] : host_tables)
    if (name == table) {
      std::cout << (table == "faults" ? "[[faults]]" : "[" + table + "]")
                << " — a table of the pipeline file, read by the host\n\nParameters:\n";
      print_params(*specs);
      return kExitOk;
    }
  auto registry = load_registry(common, {}, false);
  const RegisteredComponent* c = nullptr;
  try {
    c = &registry->get(name);
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitUsage;
  }
  const auto& d = c->descriptor;
  std::cout << fmt::format("{} — {}\n\n", c->info.name, c->info.description);
  std::cout << fmt::format("  kind:        {}\n  version:     {}\n  library:     {} ({})\n", to_string(c->info.kind),
                           c->info.version, std::string(d.library), c->library_path);
  std::cout << fmt::format("  built with:  SDK {}, ABI {}.{}, {}\n", std::string(d.sdk_version), d.abi_major,
                           d.api_minor, std::string(d.compiler));
  if (!c->info.traits.empty()) {
    std::string t;
    for (auto& s : c->info.traits) t += (t.empty() ? "" : ", ") + s;
    std::cout << "  traits:      " << t << "\n";
  }
  std::cout << "\nParameters:\n";
  print_params(c->info.params);
  // The host's own keys of the kind's table ([[features]] points and target).
  if (const KindRow* row = find_kind(c->info.kind); row && !host_keys(row->kind).empty()) {
    std::cout << "\nKeys every " << table_header(*row) << " table has (read by the host):\n";
    print_params(host_keys(row->kind));
  }
  return kExitOk;
}

}  // namespace softservo::host
