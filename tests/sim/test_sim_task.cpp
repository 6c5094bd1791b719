// The default task, configs/sim_point_2dof.toml, end to end through the host:
// it converges with sim.truth at camera roll 0 and 30°, and at half and
// twice the default Young's modulus. Also: its target is where the middle
// marker appears for a known, reachable deformation.
#include "host_task_run.hpp"
#include "sim_test_util.hpp"

#include <doctest/doctest.h>

#include <toml++/toml.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace {

const std::string kConfig = std::string(SOFTSERVO_SOURCE_DIR) + "/configs/sim_point_2dof.toml";

nlohmann::json run(const std::string& name, const std::string& sets) {
  return simtest::run_task(kConfig, std::string(SOFTSERVO_BINARY_DIR) + "/test_sim_task/" + name, sets);
}

}  // namespace

TEST_CASE("the default task's target is the middle marker at a known deformation") {
  const auto cfg = toml::parse_file(kConfig);
  const auto* target = cfg["features"][0]["target"].as_array();
  REQUIRE(target);
  const Eigen::Vector2d t(target->get(0)->value<double>().value(), target->get(1)->value<double>().value());
  auto w = simtest::world();
  w->start();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.008, 0.010, 0.0);  // the recorded configuration
  w->body().set_grasp_motion(0, T);
  REQUIRE(w->body().solve().converged);
  Eigen::Vector2d p;
  REQUIRE(w->camera().project(w->body().marker_position(2), p));
  CHECK((p - t).norm() < 0.1);
}

TEST_CASE("configs/sim_point_2dof.toml converges (roll 0, roll 30, E/2, 2E)") {
  struct Case {
    const char* name;
    const char* sets;
  };
  for (const Case c :
       {Case{"roll0", ""}, Case{"roll30", "--set world.camera.roll_deg=30"},
        Case{"soft", "--set world.object.young_modulus=5e4"}, Case{"stiff", "--set world.object.young_modulus=2e5"}}) {
    CAPTURE(c.name);
    const auto s = run(c.name, c.sets);
    std::printf("%-6s converged=%d stop=%s converge_time=%s final_error_norm=%.3f cycles=%d wall=%.2fs\n", c.name,
                s.value("converged", false), s.value("stop_reason", std::string("?")).c_str(),
                s["converge_time_s"].dump().c_str(), s.value("final_error_norm", -1.0), s.value("cycles", 0),
                s.value("wall_time_s", -1.0));
    CHECK(s.value("converged", false));
    CHECK(s.value("final_error_norm", 1e9) < 1.5);
  }
}
