#include "run/units.hpp"

#include "plugin/registry.hpp"

namespace softservo::host {

namespace {

std::string axis_unit(const ComponentConfig& robot) {
  if (!robot.component) return "";
  for (const auto& spec : robot.component->info.params) {
    if (spec.name() != "max_velocity" && spec.name() != "max_speed") continue;
    const std::string& u = spec.unit();
    if (u.size() < 3 || u.compare(u.size() - 2, 2, "/s") != 0) return "";
    const std::string axis = u.substr(0, u.size() - 2);
    return axis == "x units" ? "" : axis;
  }
  return "";
}

}  // namespace

RunUnits run_units(const PipelineConfig& cfg, const Pipeline& p) {
  RunUnits u;
  for (std::size_t i = 0; i < p.features.size(); ++i) {
    const auto& f = p.features[i];
    const std::string unit = f.feature->unit();
    const std::string name = i < cfg.features.size() ? cfg.features[i].plugin : "";
    for (int j = 0; j < f.dim; ++j) {
      u.eta_features.push_back(name);
      u.eta_units.push_back(unit);
    }
  }
  for (std::size_t i = 0; i < p.robots.size(); ++i) {
    const std::string unit = i < cfg.robots.size() ? axis_unit(cfg.robots[i]) : "";
    for (int j = 0; j < p.robots[i].dof; ++j) u.x_units.push_back(unit);
  }
  return u;
}

}  // namespace softservo::host
