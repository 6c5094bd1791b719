// Start-up under a rolled camera, end to end through the host: a task whose
// angle feature starts on the ±π seam (the beam at 170°), tasks whose
// initialisation phase builds Â one column at a time past the condition
// guard's bound (the plates at 90°), and a task whose tracker has to find
// its markers wherever the roll puts them (fig15a at 45°, 1 px of noise,
// several noise draws; its targets turned with the camera). Each converged as at roll 0° once the cause was
// fixed, and each failed before: the beam chased the long way round for 60 s,
// the plates stopped on "ill-conditioned Jacobian estimate" during the test
// motions, fig15a lost a point started on plain texture within 1 s.
#include "host_task_run.hpp"

#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

namespace {

const std::string kOut = std::string(SOFTSERVO_BINARY_DIR) + "/test_rolled_startup";

std::string config(const std::string& name) { return std::string(SOFTSERVO_SOURCE_DIR) + "/configs/" + name; }

nlohmann::json run(const std::string& cfg, const std::string& name, const std::string& sets) {
  return simtest::run_task(config(cfg), kOut + "/" + name, sets + " --quiet", false);
}

// A pixel target of the unrolled camera, turned with the camera by roll_deg
// about its principal point (319.5, 239.5): the same physical pose.
std::string rolled_target(double u, double v, double roll_deg) {
  const double r = roll_deg * M_PI / 180.0, du = u - 319.5, dv = v - 239.5;
  return "[" + std::to_string(319.5 + std::cos(r) * du + std::sin(r) * dv) + ", " +
         std::to_string(239.5 - std::sin(r) * du + std::cos(r) * dv) + "]";
}

void check_converged(const nlohmann::json& s) {
  INFO("stop_reason: " << s.value("stop_reason", std::string("?")));
  CHECK(s.at("converged").get<bool>());
}

}  // namespace

TEST_CASE("beam_two_grippers at a camera roll of 170° converges: its angle's error is wrapped") {
  // The same shape as at roll 0°: the angle target turned by the roll
  // (−0.270869 − 170° wrapped into (−π, π] is +3.045257); the curvature does
  // not change with the roll. The start, −2.967 rad, and the target sit on
  // either side of the seam: plainly differenced, Δη = −6.01 rad.
  const double target = std::remainder(-0.270869 - 170.0 * M_PI / 180.0, 2 * M_PI);
  const auto s = run("shape/beam_two_grippers.toml", "beam_roll170",
                     "--set world.camera.roll_deg=170 --set 'features[0].target=[" + std::to_string(target) + "]'");
  check_converged(s);
  CHECK(std::fabs(s.at("final_error")[0].get<double>()) < 0.01);
}

TEST_CASE("both plate tasks at a camera roll of 90° converge: the guard judges only a complete Â") {
  for (const char* task : {"plate_corner_lift", "plate_edge_lift"}) {
    CAPTURE(task);
    const auto s =
        run(std::string("shape/") + task + ".toml", std::string(task) + "_roll90", "--set world.camera.roll_deg=90");
    check_converged(s);
  }
}

TEST_CASE("fig15a at a camera roll of 45° with 1 px of noise converges, over several noise draws") {
  // The targets turned with the camera (the pose of Fig. 15(a)); the tracker
  // finds its two dots wherever the roll put them.
  const std::string targets = " --set 'features[0].target=" + rolled_target(314.03, 203.53, 45.0) + "'" +
                              " --set 'features[1].target=" + rolled_target(377.82, 265.36, 45.0) + "'";
  for (const int seed : {1, 2, 3}) {
    CAPTURE(seed);
    const auto s =
        run("paper/fig15a.toml", "fig15a_roll45_seed" + std::to_string(seed),
            "--set world.camera.roll_deg=45 --set world.camera.noise_px=1 --set task.seed=" + std::to_string(seed) +
                targets);
    check_converged(s);
  }
}
