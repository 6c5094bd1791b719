// Pipeline files: validation against declared parameters with file:line:col
// and suggestions, --set overrides, defaults, dimension checks.
#include "config/document.hpp"
#include "run/pipeline.hpp"
#include "test_support.hpp"

#include <doctest/doctest.h>

#include <algorithm>

using namespace softservo;
using namespace softservo::host;

namespace {

const char* kGood = R"([task]
name = "t"
tolerance = 1.0

[tracker]
plugin = "linear"

[[features]]
plugin = "point"
points = [0]
target = [340.0, 250.0]

[estimator]
plugin = "broyden"
gain = 0.01

[controller]
plugin = "robust_passivity"

[[robots]]
plugin = "mock"
dof = 2
)";

std::string with(const std::string& from, const std::string& to) {
  std::string s = kGood;
  const auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  // One registry for every case: loading the plugins is most of the time
  // of a case (about a second on a loaded machine), and resolving never
  // changes the registry.
  static const auto registry = softservo::testing::build_registry();
  try {
    auto cfg = ConfigDocument::parse(text, "pipe.toml", overrides).resolve(*registry);
    Pipeline::build(cfg, *registry);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a good file resolves with defaults filled in") {
  auto registry = softservo::testing::build_registry();
  auto cfg = ConfigDocument::parse(kGood, "pipe.toml").resolve(*registry);
  CHECK(cfg.task.period == doctest::Approx(0.004));
  CHECK(cfg.features.at(0).target == std::vector<double>{340.0, 250.0});
  CHECK(cfg.estimator.params.values().at("gain") == Value(0.01));
  CHECK(cfg.controller.params.values().at("damping") == Value(Doubles{5.0}));
  // The resolved config carries the defaults, so it can be run again as is.
  CHECK(cfg.resolved_toml.find("damping") != std::string::npos);
  auto again = ConfigDocument::parse(cfg.resolved_toml, "resolved.toml").resolve(*registry);
  CHECK(again.resolved_toml == cfg.resolved_toml);
  auto p = Pipeline::build(cfg, *registry);
  CHECK(p.m == 2);
}

TEST_CASE("a misspelt key gives file:line:col and the right spelling") {
  CHECK(error_of(with("gain = 0.01", "gian = 0.01")) ==
        "pipe.toml:15:1: unknown key 'gian' in [estimator] (broyden); did you mean 'gain'?");
  CHECK(error_of(with("[tracker]", "[trakcer]")).find("unknown table 'trakcer'; did you mean 'tracker'?") !=
        std::string::npos);
}

TEST_CASE("an out-of-range value gives the allowed range") {
  CHECK(error_of(with("gain = 0.01", "gain = 1.5")) ==
        "pipe.toml:15:8: [estimator] (broyden) gain: must be in (0.0, 1.0], got 1.5");
  CHECK(error_of(with("gain = 0.01", "gain = \"fast\"")).find("gain: must be of type float, got 'fast' (a string)") !=
        std::string::npos);
}

TEST_CASE("unknown plugin names are located and get a suggestion") {
  CHECK(error_of(with("plugin = \"broyden\"", "plugin = \"broydn\""))
            .find("pipe.toml:14:10: unknown estimator 'broydn'; did you mean 'broyden'?") == 0);
}

TEST_CASE("dimension checks: targets, robots' DOFs, tolerance, point indices") {
  CHECK(error_of(with("target = [340.0, 250.0]", "target = [340.0]"))
            .find("[features[0]] target has 1 values, but point has dimension 2") != std::string::npos);
  // more robot axes than feature values (m = 2 < n = 3)
  CHECK(error_of(with("dof = 2", "dof = 3"))
            .find("the features give m = 2 values but the robots have n = 3 coordinates; more robot axes than "
                  "feature values (a redundant robot) is not supported") != std::string::npos);
  CHECK(error_of(with("tolerance = 1.0", "tolerance = [1.0, 1.0, 1.0]")).find("tolerance has 3 values") !=
        std::string::npos);
  auto registry = softservo::testing::build_registry();
  auto cfg = ConfigDocument::parse(with("points = [0]", "points = [3]"), "pipe.toml").resolve(*registry);
  auto p = Pipeline::build(cfg, *registry);
  CHECK_THROWS_WITH(p.check_points(cfg, 1), doctest::Contains("pipe.toml:10:10: [features[0]] uses point 3"));
}

TEST_CASE("--set overrides: dotted keys, array elements, bare words, errors") {
  auto registry = softservo::testing::build_registry();
  auto cfg = ConfigDocument::parse(
                 kGood, "pipe.toml",
                 {"tracker.roll_deg=30", "features[0].target=[400, 220]", "estimator.gain=0.5", "task.name=renamed"})
                 .resolve(*registry);
  CHECK(cfg.tracker.params.values().at("roll_deg") == Value(30.0));
  CHECK(cfg.features[0].target == std::vector<double>{400.0, 220.0});
  CHECK(cfg.estimator.params.values().at("gain") == Value(0.5));
  CHECK(cfg.task.name == "renamed");
  CHECK(error_of(kGood, {"estimator.gain=2"})
            .find("--set estimator.gain=2:1:5: [estimator] (broyden) gain: must be in (0.0, 1.0]") == 0);
  CHECK(error_of(kGood, {"features[4].target=[1,2]"}).find("index 4 is out of range") != std::string::npos);
  CHECK(error_of(kGood, {"nokey"}).find("an override must be KEY=VALUE") != std::string::npos);
}

TEST_CASE("syntax errors are located") { CHECK(error_of("[task]\nperiod = = 3\n").find("pipe.toml:2:") == 0); }

// task.period = 1e-300 is inside (0, 1], and such a run would never end while its log grew without bound.
TEST_CASE("a period below 0.1 ms, or a task of more than 10^7 cycles, is refused at its key") {
  CHECK(error_of(with("tolerance = 1.0", "tolerance = 1.0\nperiod = 1e-300")) ==
        "pipe.toml:4:10: [task] period: must be in [0.0001, 1.0], got 1e-300");
  CHECK(error_of(with("tolerance = 1.0", "tolerance = 1.0\nperiod = 0.0001\nduration = 1000.0")).empty());
  const std::string too_long = error_of(with("tolerance = 1.0", "tolerance = 1.0\nduration = 1e9"));
  CHECK(too_long.find("pipe.toml:4:12: ") == 0);
  CHECK(too_long.find("2.5e+11 cycles, more than the 1e+07 a run may have") != std::string::npos);
  CHECK(too_long.find("use at most duration = 40000 s") != std::string::npos);
  // The same through --set: located at the override.
  CHECK(error_of(kGood, {"task.duration=1e12"}).find("--set task.duration=1e12:") == 0);
  CHECK(error_of(kGood, {"task.period=1e-300"}).find("--set task.period=1e-300:") == 0);
}

// A 50,000-deep table header would overflow the TOML parser's
// stack (SIGSEGV). Integer indices beyond int are refused by the settings
// binding ("out of range"), tested with the features' points.
TEST_CASE("keys nested deeper than 64 levels are refused at the segment, before the parser recurses") {
  auto deep = [](int n) {
    std::string key = "a";
    for (int i = 1; i < n; ++i) key += ".a";
    return key;
  };
  const std::string good = kGood;
  const auto line_after_good = std::to_string(std::count(good.begin(), good.end(), '\n') + 1);
  const std::string header = error_of(good + "\n[" + deep(50000) + "]\n");
  CHECK(header.find("pipe.toml:" + std::to_string(std::stoi(line_after_good) + 1) + ":129: ") == 0);
  CHECK(header.find("a key nested deeper than 64 levels") != std::string::npos);
  CHECK(error_of(good + deep(65) + " = 1\n").find("pipe.toml:" + line_after_good + ":128: ") == 0);
  CHECK(error_of(kGood, {"world.x={" + deep(100) + "=1}"}).find("--set world.x={") == 0);
  // Depth 64 itself, dots in values and in strings are not keys' depth.
  CHECK(error_of(std::string(kGood) + "[" + deep(64) + "]\n").find("nested deeper") == std::string::npos);
  CHECK(error_of(with("target = [340.0, 250.0]",
                      "target = [340.0, 250.0] # " + deep(100) + "\n" + "# " + std::string(200, '.')))
            .empty());
  CHECK(error_of(with("name = \"t\"", "name = \"" + deep(100) + "\"")).empty());
  CHECK(error_of(with(
                     "tolerance = 1.0", "tolerance = [\n" +
                                            [] {
                                              std::string v;
                                              for (int i = 0; i < 100; ++i) v += "1.5, ";
                                              return v;
                                            }() +
                                            "1.5]"))
            .find("nested deeper") == std::string::npos);
}

TEST_CASE("integer indices beyond int are refused, not narrowed") {
  for (const char* v : {"2147483648", "4294967296", "4294967295"})
    CHECK(error_of(kGood, {std::string("features[0].points=[") + v + "]"}).find("is out of range") !=
          std::string::npos);
}
