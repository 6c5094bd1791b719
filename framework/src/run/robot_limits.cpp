#include "run/robot_limits.hpp"

#include "run/pipeline.hpp"
#include "run/safety.hpp"

#include <cmath>

namespace softservo::host {

namespace {

// The robot declares a bound for at least one of its coordinates.
bool declares_box(const RobotSlot& r) {
  Vector lo(r.dof), hi(r.dof);
  if (!declared_workspace(*r.robot, lo, hi)) return false;
  for (int j = 0; j < r.dof; ++j)
    if (std::isfinite(lo(j)) || std::isfinite(hi(j))) return true;
  return false;
}

}  // namespace

std::vector<std::string> unbounded_robots(const PipelineConfig& cfg, const Pipeline& p) {
  std::vector<std::string> out;
  const bool pipeline_speed = !cfg.safety.max_velocity.empty();
  const bool pipeline_box = !cfg.safety.box_min.empty() || !cfg.safety.box_max.empty();
  for (std::size_t i = 0; i < p.robots.size(); ++i) {
    const RobotSlot& r = p.robots[i];
    const bool speed = pipeline_speed || std::isfinite(r.robot->max_velocity());
    const bool box = pipeline_box || declares_box(r);
    if (speed) continue;
    const std::string name = i < cfg.robots.size() ? cfg.robots[i].plugin : std::string("?");
    out.push_back("[" + r.table + "] (" + name + ") declares no velocity limit" + (box ? "" : " and no workspace") +
                  ", and [safety] sets no max_velocity" + (box ? "" : " and no box_min/box_max") +
                  ": nothing but the control law bounds its commands (state them in [safety])");
  }
  return out;
}

}  // namespace softservo::host
