// `softservo conformance LIB_OR_NAME`: runs the conformance kit
// (sdk/conformance) on every component a plugin library exports, or on one
// component found by name on the plugin search path. One line per check and
// always the summary line; exit 0 when nothing failed, 1 on any FAIL, 2 when
// the target is not found or a --set is bad, 3 when nothing failed but a
// component went untested (every check of its kind skipped). `--list` prints
// the checks.
#include "cli/commands.hpp"
#include "cli/load.hpp"
#include "config/toml_convert.hpp"
#include "plugin/elf_descriptor.hpp"
#include "util/messages.hpp"
#include "util/suggest.hpp"

#include <softservo/conformance/conformance.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>

namespace softservo::host {

namespace {

bool looks_like_file(const std::string& target) {
  return target.find('/') != std::string::npos || target.ends_with(".so") || std::filesystem::exists(target);
}

namespace cf = softservo::conformance;

int list_checks() {
  std::cout << fmt::format("{:<10} {:<20} {}\n", "kind", "check", "passing it proves");
  for (const auto& c : cf::list_checks()) std::cout << fmt::format("{:<10} {:<20} {}\n", c.kinds, c.name, c.proves);
  std::cout << "Every check runs in its own process: an exception, abort or crash in plugin code is a FAIL of that "
               "check, and the others still run.\n";
  return kExitOk;
}

// The --set values as typed values, each checked against the declaration of
// every component under test that declares its key. Throws Error with the
// one-line reason.
std::map<std::string, Value> parse_overrides(const std::vector<std::string>& overrides,
                                             const std::vector<const RegisteredComponent*>& subjects) {
  std::map<std::string, Value> out;
  for (const auto& text : overrides) {
    const auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0) throw Error("--set " + text + ": expected KEY=VALUE, e.g. --set mode=norm");
    const std::string key = text.substr(0, eq), value_text = text.substr(eq + 1);
    std::vector<const ParamSpec*> specs;
    std::vector<std::string> declared;
    for (const auto* c : subjects)
      for (const auto& p : c->info.params) {
        declared.push_back(p.name());
        if (p.name() == key) specs.push_back(&p);
      }
    if (specs.empty())
      throw Error("--set " + text + ": no component under test declares '" + key + "'" + did_you_mean(key, declared));
    // A TOML value; a bare word that is not one is a string (as for `run --set`).
    toml::table doc;
    try {
      doc = toml::parse("v = " + value_text);
    } catch (const toml::parse_error&) {
      doc = toml::table{{"v", value_text}};
    }
    const toml::node& node = *doc.get("v");
    std::optional<Value> value;
    for (const ParamSpec* spec : specs) {
      auto v = node_to_value(node, *spec);
      if (!v) throw Error("--set " + text + ": " + type_error(*spec, node));
      if (auto why = spec->check(*v); !why.empty()) throw Error("--set " + text + ": " + why);
      if (!value) value = std::move(v);
    }
    out[key] = *value;
  }
  return out;
}

// Prints each result as it comes and counts it; a known failure is shown as
// KNOWN and counted as skipped, an expected UNTESTED is shown and not counted.
cf::Sink printer(const ConformanceCommandOptions& options, cf::Tally& tally) {
  return [&options, &tally](const cf::Result& r) {
    const bool known =
        r.outcome == cf::Outcome::Fail && std::find(options.known_failures.begin(), options.known_failures.end(),
                                                    r.component + ":" + r.check) != options.known_failures.end();
    if (known) {
      // Shown in full, so a known failure stays visible; counted as skipped.
      std::cout << "KNOWN " << cf::format(r).substr(4) << std::endl;
      tally.add(cf::Result{r.component, r.check, cf::Outcome::Skip, r.measured, r.expected});
      return;
    }
    if (r.outcome == cf::Outcome::Untested &&
        std::find(options.untested_ok.begin(), options.untested_ok.end(), r.component) != options.untested_ok.end()) {
      std::cout << cf::format(r) << " (expected: --untested-ok)" << std::endl;
      return;
    }
    tally.add(r);
    std::cout << cf::format(r) << std::endl;
  };
}

}  // namespace

int conformance_command(const CommonOptions& common, const ConformanceCommandOptions& options) {
  if (options.list) return list_checks();
  const std::string& target = options.target;
  if (target.empty()) {
    print_error("conformance needs a plugin library file or a component name (or --list to see the checks)");
    return kExitUsage;
  }
  cf::Tally tally;
  const cf::Sink print = printer(options, tally);
  cf::Options opt;
  opt.seed = options.seed;
  opt.points = options.points;
  try {
    opt.peer = cf::split_command(options.peer);
  } catch (const std::exception& e) {
    print_error(std::string("--peer: ") + e.what());
    return kExitUsage;
  }

  Registry registry;
  std::vector<const RegisteredComponent*> subjects;
  std::string library;
  if (looks_like_file(target)) {
    if (!std::filesystem::exists(target)) {
      print_error(target + ": no such file");
      return kExitUsage;
    }
    library = target;
    const std::string label = std::filesystem::path(target).filename().string();
    // Rule 1 first: the descriptor straight from the file.
    auto desc = read_descriptor(target);
    if (auto* why = std::get_if<std::string>(&desc)) {
      print({label, "descriptor", cf::Outcome::Fail, *why, "a softservo plugin descriptor"});
    } else {
      cf::check_descriptor(std::get<PluginDescriptor>(desc), label, print);
    }
    if (tally.fail == 0) {
      if (auto failure = registry.add_library(target))
        print({label, "load", cf::Outcome::Fail, failure->reason, "loads and lists its components"});
      else
        for (const auto& c : registry.components()) subjects.push_back(&c);
      // A component the host skips (no name or factory, a kind it does not
      // know) is never checked below: the library fails to load it.
      for (const auto& skipped : registry.failures())
        print({label, "load", cf::Outcome::Fail, skipped.reason, "every component listed is one the host can use"});
      if (tally.fail == 0)
        print({label, "load", cf::Outcome::Pass, fmt::format("{} components exported", subjects.size()),
               "loads and lists its components"});
    }
  } else {
    auto loaded = load_registry(common, {}, false);
    const RegisteredComponent* c = nullptr;
    try {
      c = &loaded->get(target);
    } catch (const std::exception& e) {
      print_error(e.what());
      return kExitUsage;
    }
    library = c->library_path;
    // Load only that library again, so the checks see nothing else.
    if (auto failure = registry.add_library(c->library_path)) {
      print_error(failure->message());
      return kExitUsage;
    }
    cf::check_descriptor(c->descriptor, std::filesystem::path(library).filename().string(), print);
    if (const auto* again = registry.find(target)) subjects.push_back(again);
  }

  try {
    opt.overrides = parse_overrides(options.overrides, subjects);
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitUsage;
  }
  for (const auto* c : subjects) cf::check_component(c->info, opt, print);

  std::cout << fmt::format("conformance: {} passed, {} failed, {} skipped{} — {}\n", tally.pass, tally.fail, tally.skip,
                           tally.untested ? fmt::format(", {} untested", tally.untested) : std::string(), library);
  if (tally.fail > 0) return kExitNotConverged;
  return tally.untested > 0 ? kExitUntested : kExitOk;
}

}  // namespace softservo::host
