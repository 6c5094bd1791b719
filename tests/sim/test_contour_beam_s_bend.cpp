// configs/shape/contour_beam_s_bend.toml end to end (contour_task_check.hpp): converges
// with Broyden at its recorded pose, under 0.5 px of image noise (seeds 1-3)
// and under a 30° camera roll (the target recorded by the rolled camera).
#include "contour_task_check.hpp"

TEST_CASE(
    "configs/shape/contour_beam_s_bend.toml: converges at its recorded pose, with noise 0.5 px (3 seeds), roll 30") {
  // Recorded at x* = x(0) + [-0.012, 0.030] m, by find-target with this velocity and time (the config's header).
  contour_task::check("contour_beam_s_bend", Eigen::Vector2d(-0.012, 0.030), "[-0.001, 0.0025]", 12);
}
