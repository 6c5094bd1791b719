// The checks every component kind shares: complete metadata, complete
// parameter declarations, defaults that validate, bad values refused, and
// construction / destruction that leak nothing.
#include "kit.hpp"

#include <algorithm>
#include <cctype>
#include <functional>
#include <regex>
#include <set>

namespace softservo::conformance::detail {

namespace {

void check_metadata(const ComponentInfo& info, const Shape&, const Options&, Reporter& r) {
  std::vector<std::string> missing;
  static const std::regex name_re("[a-z][a-z0-9_.-]*");
  static const std::regex semver_re("[0-9]+\\.[0-9]+\\.[0-9]+([-+][0-9A-Za-z.-]+)?");
  if (!std::regex_match(info.name, name_re)) missing.push_back("name '" + info.name + "' is not [a-z][a-z0-9_.-]*");
  if (!std::regex_match(info.version, semver_re))
    missing.push_back("version '" + info.version + "' is not semantic (MAJOR.MINOR.PATCH)");
  if (info.description.empty()) missing.emplace_back("description is empty");
  if (info.description.find('\n') != std::string::npos) missing.emplace_back("description is not one line");
  if (!info.make) missing.emplace_back("no factory");
  if (!find_kind(info.kind))
    missing.push_back(fmt::format("kind {} is none of this SDK's kinds", static_cast<int>(info.kind)));
  if (missing.empty())
    r.pass("metadata",
           fmt::format("{} {} {}: \"{}\"", softservo::to_string(info.kind), info.name, info.version, info.description),
           "kind, name, semantic version, one-line description");
  else {
    std::string m;
    for (auto& s : missing) m += (m.empty() ? "" : "; ") + s;
    r.fail("metadata", m, "kind, name, semantic version, one-line description");
  }
}

void check_parameters(const ComponentInfo& info, const Shape&, const Options&, Reporter& r) {
  const std::string expected =
      "each parameter: a name, a description, a default or required/optional, and a range or set "
      "for every scalar number (arrays: a range or a size)";
  std::vector<std::string> problems;
  std::set<std::string> seen;
  static const std::regex name_re("[A-Za-z][A-Za-z0-9_]*(\\.[A-Za-z][A-Za-z0-9_]*)*");
  // Keys the host reads itself; a component may not declare them.
  std::vector<std::string> reserved{"plugin"};
  if (const KindRow* row = find_kind(info.kind))
    for (std::string_view key : row->host_keys) reserved.emplace_back(key);
  for (const auto& p : info.params) {
    const std::string& n = p.name();
    if (!std::regex_match(n, name_re)) problems.push_back("'" + n + "': not a valid key");
    if (!seen.insert(n).second) problems.push_back("'" + n + "': declared twice");
    if (std::find(reserved.begin(), reserved.end(), n) != reserved.end())
      problems.push_back("'" + n + "': reserved for the host");
    if (p.doc().empty()) problems.push_back("'" + n + "': no description");
    if ((p.type() == ParamType::Int || p.type() == ParamType::Double) && !p.has_bounds())
      problems.push_back("'" + n + "': a number without a range (use range(), at_least() or above())");
    if ((p.type() == ParamType::Ints || p.type() == ParamType::Doubles) && !p.has_bounds() && p.size() < 0 &&
        !p.scalar_ok())
      problems.push_back("'" + n + "': an array without a range or size");
  }
  if (problems.empty()) {
    int free_form = 0;
    for (const auto& p : info.params)
      if (!p.has_bounds() && p.allowed().empty() && p.type() != ParamType::Bool) ++free_form;
    r.pass("parameters",
           fmt::format("{} parameters declared completely ({} free-form: texts, matrices, unbounded arrays)",
                       info.params.size(), free_form),
           expected);
  } else {
    std::string m;
    for (auto& s : problems) m += (m.empty() ? "" : "; ") + s;
    r.fail("parameters", m, expected);
  }
}

void check_defaults(const ComponentInfo& info, const Shape&, const Options&, Reporter& r) {
  std::vector<std::string> bad;
  int defaulted = 0, required = 0;
  for (const auto& p : info.params) {
    if (p.presence() == ParamSpec::Presence::Required) ++required;
    if (!p.default_value()) continue;
    ++defaulted;
    if (auto why = p.check(*p.default_value()); !why.empty())
      bad.push_back(p.name() + " = " + softservo::to_string(*p.default_value()) + ": " + why);
  }
  const std::string expected = "every default passes its own declaration";
  if (bad.empty())
    r.pass("defaults", fmt::format("{} defaults valid, {} required keys", defaulted, required), expected);
  else {
    std::string m;
    for (auto& s : bad) m += (m.empty() ? "" : "; ") + s;
    r.fail("defaults", m, expected);
  }
}

void check_bad_values(const ComponentInfo& info, const Shape&, const Options&, Reporter& r) {
  const std::string expected = "each bad value refused with a message naming what is allowed";
  if (info.params.empty()) {
    r.skip("bad-values", "not applicable: no parameters");
    return;
  }
  std::vector<std::string> accepted;
  std::string example;
  for (const auto& p : info.params) {
    if (p.is_alias()) continue;  // a former name of another parameter
    auto [v, how] = bad_value(p);
    const std::string why = p.check(v);
    if (why.empty())
      accepted.push_back(p.name() + " = " + softservo::to_string(v) + " (" + how + ")");
    else if (example.empty() || how.rfind("out of range", 0) == 0)
      example = p.name() + " = " + softservo::to_string(v) + ": \"" + why + "\"";
  }
  if (accepted.empty())
    r.pass("bad-values", fmt::format("{} of {} refused, e.g. {}", info.params.size(), info.params.size(), example),
           expected);
  else {
    std::string m;
    for (auto& s : accepted) m += (m.empty() ? "" : "; ") + s;
    r.fail("bad-values", "accepted: " + m, expected);
  }
}

// Net heap growth of `rounds` calls of `make`, in bytes: usable bytes taken
// minus returned, counted at the C allocator. (glibc's mallinfo2 is no
// substitute: it counts chunks parked in per-thread caches as in use, so it
// moves by a few bytes with the heap's layout when nothing leaks.)
long long heap_growth(const std::function<void()>& make, int rounds) {
  start_counting_allocations();
  try {
    for (int i = 0; i < rounds; ++i) make();
  } catch (...) {
    stop_counting_allocations();
    throw;
  }
  return stop_counting_allocations().net_bytes;
}

void check_leaks(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  const auto make = [&] {
    auto ctx = make_context(info, configured_params(info, shape.task_dim, opt), shape.task_dim, shape.feature_points,
                            opt.seed);
    std::unique_ptr<Component> obj = info.make(ctx);
  };
  try {
    // Warm up: first-use statics (locale, caches) allocate once and stay.
    for (int i = 0; i < 3; ++i) make();
    // A sanitized build cannot count; its LeakSanitizer reports leaks at exit.
    if (!allocation_counter_ready(r, "leaks")) return;
    constexpr int kRounds = 32;
    const double first = double(heap_growth(make, kRounds)) / kRounds;
    const double second = double(heap_growth(make, kRounds)) / kRounds;
    // A leak grows the heap in both rounds; a cache that fills once does not.
    const bool leak = first >= 1.0 && second >= 1.0;
    r.verdict(!leak, "leaks",
              fmt::format("heap growth per construct+destroy: {} B, then {} B ({} cycles each, counted at the C "
                          "allocator)",
                          num(first), num(second), kRounds),
              "no growth (< 1 B/cycle in at least one round)");
  } catch (const std::exception& e) {
    r.fail("leaks", std::string("construction threw during the leak check: ") + e.what(),
           "constructs repeatedly with the same config");
  }
}

}  // namespace

std::vector<Check> declaration_checks() {
  return {
      {"metadata", "kind, name, semantic version and a one-line description are filled in", check_metadata},
      {"parameters", "every parameter is declared completely (description, default or presence, range or set)",
       check_parameters},
      {"defaults", "every default passes its own declaration", check_defaults},
      {"bad-values", "a value outside each declaration is refused with a message", check_bad_values},
  };
}

std::vector<Check> lifecycle_checks() {
  return {{"leaks", "constructing and destroying the component leaks no heap memory", check_leaks}};
}

}  // namespace softservo::conformance::detail
