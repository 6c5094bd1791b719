// Entry points of the kit: the library descriptor check and the per-component
// sequence (declaration checks, construction, lifecycle checks, then the
// checks of the kind), each check in its own child process.
#include "isolate.hpp"
#include "kit.hpp"

#include <Eigen/Core>

#include <cstdio>
#include <cstring>
#include <optional>

namespace softservo::conformance {

const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::Pass:
      return "PASS";
    case Outcome::Fail:
      return "FAIL";
    case Outcome::Skip:
      return "SKIP";
    case Outcome::Untested:
      return "UNTESTED";
  }
  return "?";
}

std::string format(const Result& r) {
  if (r.outcome == Outcome::Skip) return fmt::format("SKIP  {:<18} {:<16} {}", r.component, r.check, r.expected);
  if (r.outcome == Outcome::Untested) return fmt::format("UNTESTED  {:<18} {}", r.component, r.expected);
  return fmt::format("{}  {:<18} {:<16} {} (expected: {})", to_string(r.outcome), r.component, r.check, r.measured,
                     r.expected);
}

void Tally::add(const Result& r) {
  switch (r.outcome) {
    case Outcome::Pass:
      ++pass;
      break;
    case Outcome::Fail:
      ++fail;
      break;
    case Outcome::Skip:
      ++skip;
      break;
    case Outcome::Untested:
      ++untested;
      break;
  }
}

namespace {

// A fixed-size char field: its text, and whether it is NUL-terminated.
template <std::size_t N>
std::pair<std::string, bool> field(const char (&f)[N]) {
  const void* end = std::memchr(f, '\0', N);
  return {std::string(f, end ? static_cast<const char*>(end) - f : N), end != nullptr};
}

}  // namespace

void check_descriptor(const PluginDescriptor& d, const std::string& library, const Sink& sink) {
  std::vector<std::string> problems;
  auto text = [&](const char* what, auto& f) {
    auto [s, terminated] = field(f);
    if (!terminated)
      problems.push_back(std::string(what) + " is not NUL-terminated");
    else if (s.empty())
      problems.push_back(std::string(what) + " is empty");
    return s;
  };
  const auto magic = text("magic", d.magic);
  const auto sdk = text("sdk_version", d.sdk_version);
  const auto compiler = text("compiler", d.compiler);
  const auto lib = text("library", d.library);
  if (magic != kDescriptorMagic) problems.push_back("magic is '" + magic + "', not " + kDescriptorMagic);
  if (d.abi_major != SOFTSERVO_ABI_MAJOR)
    problems.push_back(fmt::format("ABI major {} (this SDK: {})", d.abi_major, SOFTSERVO_ABI_MAJOR));
  if (d.api_minor > SOFTSERVO_API_MINOR)
    problems.push_back(fmt::format("API minor {} is newer than this SDK's {}", d.api_minor, SOFTSERVO_API_MINOR));
  if (!compiler.empty() && compiler != SOFTSERVO_COMPILER_ID)
    problems.push_back("compiler " + compiler + " (this SDK: " SOFTSERVO_COMPILER_ID ")");
  if (d.eigen_version != SOFTSERVO_EIGEN_VERSION_NUMBER)
    problems.push_back(fmt::format("Eigen {} (this SDK: {})", d.eigen_version, SOFTSERVO_EIGEN_VERSION_NUMBER));
  if (d.eigen_heap != 0 && d.eigen_heap != SOFTSERVO_EIGEN_HEAP_ABI)
    problems.push_back(
        fmt::format("Eigen heap ABI {:#x} (this SDK: {:#x}: alignment in the low byte, 0x100 = via "
                    "malloc; build with the SDK's -m options and sanitizers)",
                    d.eigen_heap, SOFTSERVO_EIGEN_HEAP_ABI));
  const std::string expected = "every field filled, ABI/compiler/Eigen (version and heap) equal to this SDK's";
  const std::string& who = library;
  if (problems.empty())
    sink(Result{who, "descriptor", Outcome::Pass,
                fmt::format("{}: SDK {}, ABI {}.{}, {}, Eigen {}", lib, sdk, d.abi_major, d.api_minor, compiler,
                            d.eigen_version),
                expected});
  else {
    std::string m;
    for (auto& s : problems) m += (m.empty() ? "" : "; ") + s;
    sink(Result{who, "descriptor", Outcome::Fail, m, expected});
  }
}

namespace {

using namespace detail;

// Construction from the defaults (and the author's overrides) at the first
// shape that works; tells the parent that shape, which the remaining checks
// then use.
void construct_check(const ComponentInfo& info, const Shape&, const Options& opt, Reporter& r) {
  const Construction built = find_shape(info, opt);
  if (!built.shape) {
    if (needs_world(info, built.error)) {
      r.skip("construct", "needs a [world]: run it in a pipeline with one (" +
                              (has_trait(info, "needs-world") ? std::string("trait needs-world") : built.error) +
                              "); the remaining checks are skipped");
      return;
    }
    if (has_trait(info, "needs-data")) {
      // e.g. least_squares: without identified parameters there is no model to check.
      r.skip("construct",
             "needs identified data (trait needs-data): " + built.error + "; the remaining checks are skipped");
      return;
    }
    if (info.kind == Kind::Camera) {
      r.skip("construct", "skipped: source absent (" + built.error + "); the camera checks need a working source");
      return;
    }
    if (has_trait(info, "needs-display")) {
      // e.g. media.display: a window needs a graphical session to open in.
      r.skip("construct", "needs a graphical session (trait needs-display): " + built.error +
                              "; run the checks under one, e.g. xvfb-run");
      return;
    }
    r.fail("construct",
           (opt.points > 0 && info.kind == Kind::Feature ? fmt::format("at --points {}: ", opt.points)
                                                         : std::string("the default config does not construct: ")) +
               built.error,
           "constructs from its defaults (required keys given a valid sample value)");
    return;
  }
  if (has_trait(info, "needs-world")) {
    r.skip("construct",
           "needs a [world] (trait needs-world): constructs without one, but its checks need a "
           "pipeline with a world");
    return;
  }
  const Shape shape = *built.shape;
  std::vector<std::string> synthesized;
  configured_params(info, shape.task_dim, opt, &synthesized);
  std::string with = has_overrides(info, opt) ? "the defaults with the --set values" : "the defaults";
  if (!synthesized.empty()) {
    with += " and sample values for";
    for (auto& s : synthesized) with += " " + s;
  }
  r.pass("construct", "constructs from " + with + " at " + shape.describe(), "constructs from its defaults");
  send_note(fmt::format("shape {} {}", shape.task_dim, shape.feature_points));
}

const Check kConstruct{"construct", "the component constructs from its declared defaults (required keys sampled)",
                       construct_check};

}  // namespace

namespace {

// Forwards results to `sink` and remembers whether a check of the kind
// produced a verdict (PASS or FAIL), and the first reason one was skipped.
struct KindVerdicts {
  const Sink& sink;
  bool judged = false;
  std::string first_skip;
  Sink forward() {
    return [this](const Result& r) {
      if (r.outcome == Outcome::Pass || r.outcome == Outcome::Fail) judged = true;
      if (r.outcome == Outcome::Skip && first_skip.empty()) first_skip = r.check + ": " + r.expected;
      sink(r);
    };
  }
};

// The UNTESTED line of a component none of whose kind's checks judged it.
void report_untested(const ComponentInfo& info, const std::string& why, const Sink& sink) {
  sink(Result{info.name, "untested", Outcome::Untested, "",
              fmt::format("no {} check ran — {}; nothing of the {} contract was seen", softservo::to_string(info.kind),
                          why, softservo::to_string(info.kind))});
}

// The skip of a peer-fed component: nothing the kit can give it drives it.
bool skipped_for_peer(const ComponentInfo& info, const Options& opt) {
  return has_trait(info, "needs-peer") && !(info.kind == Kind::Robot && !opt.peer.empty());
}

}  // namespace

void check_component(const ComponentInfo& info, const Options& opt, const Sink& sink) {
  for (const Check& c : declaration_checks()) run_isolated(info, c, Shape{}, opt, sink);
  const IsolatedRun built = run_isolated(info, kConstruct, Shape{}, opt, sink);
  std::optional<Shape> shape;
  for (const auto& note : built.notes) {
    Shape s;
    if (std::sscanf(note.c_str(), "shape %d %d", &s.task_dim, &s.feature_points) == 2) shape = s;
  }
  const std::vector<Check> checks = kind_checks(info.kind);
  if (!shape) {
    // construct failed (a FAIL already) or was skipped, with its reason.
    for (const Result& r : built.results)
      if (r.outcome == Outcome::Skip && !checks.empty()) report_untested(info, "construct: " + r.expected, sink);
    return;
  }
  for (const Check& c : lifecycle_checks()) run_isolated(info, c, *shape, opt, sink);
  if (skipped_for_peer(info, opt)) {
    // Its data comes from another process (a ROS topic): the kit's own
    // images and plants cannot drive it. Construction and leaks were real.
    for (const Check& c : checks)
      sink(Result{info.name, c.name, Outcome::Skip, "",
                  "needs a live peer (trait needs-peer): its input comes from another process, not from the kit; "
                  "run it against its peer" +
                      std::string(info.kind == Kind::Robot ? " (conformance --peer \"CMD ...\")" : "")});
    if (!checks.empty()) report_untested(info, "it needs a live peer (trait needs-peer)", sink);
    return;
  }
  KindVerdicts verdicts{sink, false, {}};
  const Sink counted = verdicts.forward();
  for (const Check& c : checks) run_isolated(info, c, *shape, opt, counted);
  if (!checks.empty() && !verdicts.judged)
    report_untested(info, "every one was skipped (" + verdicts.first_skip + ")", sink);
}

std::vector<CheckDescription> list_checks() {
  std::vector<CheckDescription> out;
  out.push_back({"library", "descriptor",
                 "every descriptor field filled; ABI, compiler and Eigen (version and heap) equal to the host's"});
  out.push_back({"library", "load", "the library loads and every component it lists is one the host can use"});
  for (const Check& c : declaration_checks()) out.push_back({"all", c.name, c.proves});
  out.push_back({"all", kConstruct.name, kConstruct.proves});
  for (const Check& c : lifecycle_checks()) out.push_back({"all", c.name, c.proves});
  out.push_back({"all", "untested", "(a verdict, not a check) no check of the component's kind ran: exit code 3"});
  for (const KindRow& row : kKinds)
    for (const Check& c : kind_checks(row.kind)) {
      out.push_back({std::string(row.name), c.name, c.proves});
      if (c.also) out.push_back({std::string(row.name), c.also, c.also_proves});
    }
  return out;
}

}  // namespace softservo::conformance
