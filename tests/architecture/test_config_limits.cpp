// Every shipped pipeline (configs/**.toml) states its robots' limits in
// [safety]: a velocity limit (max_velocity) and a workspace box (box_min,
// box_max), so that no shipped task leans on a default a reader cannot see.
// Validate only, nothing runs: the file is read as TOML for the keys, and a
// pipeline whose components are all in the build is resolved and built, which
// checks each list has 1 or n entries (docs/architecture.md §2) and that no
// robot is left without a bound (run/robot_limits.hpp).
#include "cli/load.hpp"
#include "run/pipeline.hpp"
#include "run/robot_limits.hpp"

#include <doctest/doctest.h>
#include <toml++/toml.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace softservo;

namespace {

// The pipeline files under configs/: a file with [[robots]] (studies and the
// identified .params.toml are not pipelines).
std::vector<fs::path> shipped_pipelines() {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(SOFTSERVO_SOURCE_DIR) / "configs")) {
    if (!e.is_regular_file() || e.path().extension() != ".toml") continue;
    const toml::table t = toml::parse_file(e.path().string());
    if (t["robots"].as_array()) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// A component whose library this build has no copy of (ROS without ROS).
bool all_components_built(const toml::table& t, const host::Registry& reg) {
  bool ok = true;
  t.for_each([&](const toml::key&, const auto& node) {
    auto check = [&](const toml::table& tab) {
      if (const auto name = tab["plugin"].value<std::string>(); name && !reg.find(*name)) ok = false;
    };
    if constexpr (toml::is_table<decltype(node)>) check(node);
    if constexpr (toml::is_array<decltype(node)>)
      for (const auto& n : node)
        if (const auto* tab = n.as_table()) check(*tab);
  });
  return ok;
}

}  // namespace

TEST_CASE("every shipped pipeline states a velocity limit and a workspace box for its robots") {
  const auto files = shipped_pipelines();
  REQUIRE(files.size() >= 20);
  host::CommonOptions common;
  common.plugin_paths = {SOFTSERVO_PLUGIN_DIR};
  const auto registry = host::load_registry(common, {}, false);
  int built = 0;
  for (const auto& f : files) {
    const std::string name = fs::relative(f, SOFTSERVO_SOURCE_DIR).string();
    CAPTURE(name);
    const toml::table t = toml::parse_file(f.string());
    const toml::table* safety = t["safety"].as_table();
    CHECK_MESSAGE(safety, name << " has no [safety] table");
    if (!safety) continue;
    for (const char* key : {"max_velocity", "box_min", "box_max"})
      CHECK_MESSAGE(safety->contains(key), name << ": [safety] does not state " << key);
    if (!all_components_built(t, *registry)) continue;
    const auto loaded = host::load_pipeline(common, f.string(), {}, false);
    const auto p = host::Pipeline::build(loaded.config, *loaded.registry);
    CHECK_MESSAGE(host::unbounded_robots(loaded.config, p).empty(), name << ": a robot has no velocity bound");
    ++built;
  }
  MESSAGE(files.size() << " pipelines, " << built << " of them built");
}
