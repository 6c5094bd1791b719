// The paper's central contrast on the large-deformation tasks: an offline model identified near the start degrades away
// from its identification region, Broyden adapts. For every narrow-LS variant configs/shape/X_ls.toml on disk, against
// its Broyden sibling X.toml: the Broyden run converges, and the LS run fails to converge, or converges at least 1.5×
// later, or moves the robot along a path at least 1.5× longer (the sum of ‖Δx‖ over log.csv's rows). The figures are
// printed.
#include "host_task_run.hpp"
#include "shape_task_log.hpp"

#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace {

const std::string kOut = std::string(SOFTSERVO_BINARY_DIR) + "/test_shape_ls_contrast";
const std::filesystem::path kShape = std::filesystem::path(SOFTSERVO_SOURCE_DIR) / "configs" / "shape";

constexpr double kLater = 1.5;  // "markedly": converged this many times later, or a path this many times longer

// Every configs/shape/*_ls.toml, sorted (one table row each).
std::vector<std::string> ls_variants() {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(kShape)) {
    const std::string file = entry.path().filename().string();
    const std::string suffix = "_ls.toml";
    if (file.size() > suffix.size() && file.ends_with(suffix))
      names.push_back(file.substr(0, file.size() - suffix.size()));
  }
  std::sort(names.begin(), names.end());
  return names;
}

struct Outcome {
  bool converged = false;
  double converge_time = 0.0;  // s, when converged
  double path = 0.0;           // m
  std::string stop_reason;
};

Outcome run(const std::string& config, const std::string& name, bool must_succeed) {
  const auto s = simtest::run_task(config, kOut + "/" + name, "--quiet", must_succeed);
  Outcome o;
  o.converged = s.value("converged", false);
  if (o.converged) o.converge_time = s["converge_time_s"].get<double>();
  o.stop_reason = s.value("stop_reason", "?");
  o.path = simtest::path_length(simtest::read_log(kOut + "/" + name));
  return o;
}

}  // namespace

TEST_CASE(
    "configs/shape/*_ls.toml: the narrow-LS model fails, converges >= 1.5x later or takes a >= 1.5x longer path than "
    "Broyden") {
  const auto names = ls_variants();
  REQUIRE(!names.empty());
  for (const auto& name : names) {
    CAPTURE(name);
    const auto sibling = kShape / (name + ".toml");
    REQUIRE(std::filesystem::exists(sibling));
    const Outcome b = run(sibling.string(), name, true);
    const Outcome ls = run((kShape / (name + "_ls.toml")).string(), name + "_ls", false);
    std::printf("%s: broyden converged=%d t=%.2f s path=%.1f mm | LS converged=%d (%s) t=%s path=%.1f mm\n",
                name.c_str(), b.converged, b.converge_time, 1e3 * b.path, ls.converged, ls.stop_reason.c_str(),
                ls.converged ? std::to_string(ls.converge_time).c_str() : "-", 1e3 * ls.path);
    CHECK(b.converged);  // the sibling must show Broyden converging, or the contrast says nothing
    if (!b.converged) continue;
    const bool later = ls.converged && ls.converge_time >= kLater * b.converge_time;
    const bool longer = ls.path >= kLater * b.path;
    std::printf("%s: LS/broyden time %s, path %.2f\n", name.c_str(),
                ls.converged ? std::to_string(ls.converge_time / b.converge_time).c_str() : "(LS did not converge)",
                ls.path / b.path);
    CHECK((!ls.converged || later || longer));
  }
}
