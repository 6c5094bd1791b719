// Entry points of the kit: the library descriptor check and the per-component
// sequence (common checks, construction, then the checks of the kind).
#include "kit.hpp"

#include <Eigen/Core>

#include <cstring>

namespace softservo::conformance {

const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::Pass: return "PASS";
    case Outcome::Fail: return "FAIL";
    case Outcome::Skip: return "SKIP";
  }
  return "?";
}

std::string format(const Result& r) {
  if (r.outcome == Outcome::Skip) return fmt::format("SKIP  {:<18} {:<16} {}", r.component, r.check, r.expected);
  return fmt::format("{}  {:<18} {:<16} {} (expected: {})", to_string(r.outcome), r.component, r.check, r.measured,
                     r.expected);
}

void Tally::add(const Result& r) {
  switch (r.outcome) {
    case Outcome::Pass: ++pass; break;
    case Outcome::Fail: ++fail; break;
    case Outcome::Skip: ++skip; break;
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
    if (!terminated) problems.push_back(std::string(what) + " is not NUL-terminated");
    else if (s.empty()) problems.push_back(std::string(what) + " is empty");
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
    problems.push_back(fmt::format("Eigen heap ABI {:#x} (this SDK: {:#x}: alignment in the low byte, 0x100 = via "
                                   "malloc; build with the SDK's -m options and sanitizers)",
                                   d.eigen_heap, SOFTSERVO_EIGEN_HEAP_ABI));
  const std::string expected = "every field filled, ABI/compiler/Eigen (version and heap) equal to this SDK's";
  const std::string who = library;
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

void check_component(const ComponentInfo& info, const Options& opt, const Sink& sink) {
  using namespace detail;
  Reporter r(info, sink);
  check_metadata(info, r);
  check_parameters(info, r);
  check_defaults(info, r);
  check_bad_values(info, r);

  const Construction built = find_shape(info, opt.seed);
  if (!built.shape) {
    if (needs_world(info, built.error)) {
      r.skip("construct", "needs a [world]: run it in a pipeline with one (" +
                              (has_trait(info, "needs-world") ? std::string("trait needs-world") : built.error) +
                              "); the remaining checks are skipped");
      return;
    }
    if (has_trait(info, "needs-data")) {
      // e.g. least_squares: without identified parameters there is no model to check.
      r.skip("construct", "needs identified data (trait needs-data): " + built.error +
                              "; the remaining checks are skipped");
      return;
    }
    if (info.kind == Kind::Camera) {
      r.skip("construct", "skipped: source absent (" + built.error + "); the camera checks need a working source");
      return;
    }
    r.fail("construct", "the default config does not construct: " + built.error,
           "constructs from its defaults (required keys given a valid sample value)");
    return;
  }
  if (has_trait(info, "needs-world")) {
    r.skip("construct", "needs a [world] (trait needs-world): constructs without one, but its checks need a "
                        "pipeline with a world");
    return;
  }
  const Shape shape = *built.shape;
  std::vector<std::string> synthesized;
  default_params(info, shape.task_dim, &synthesized);
  std::string with = "the defaults";
  if (!synthesized.empty()) {
    with += " and sample values for";
    for (auto& s : synthesized) with += " " + s;
  }
  r.pass("construct", "constructs from " + with + " at " + shape.describe(), "constructs from its defaults");
  check_leaks(info, shape, opt, r);

  switch (info.kind) {
    case Kind::Feature: check_feature(info, shape, opt, r); break;
    case Kind::Estimator: check_estimator(info, shape, opt, r); break;
    case Kind::Controller: check_controller(info, shape, opt, r); break;
    case Kind::Tracker: check_tracker(info, shape, opt, r); break;
    case Kind::Camera: check_camera(info, shape, opt, r); break;
    case Kind::Robot: check_robot(info, shape, opt, r); break;
    case Kind::World: break;  // a world is exercised through the sim components that share it
  }
}

}  // namespace softservo::conformance
