#include "cli/pick_initial_points.hpp"

#include "cli/observer_options.hpp"
#include "observe/overlay.hpp"
#include "plugin/registry.hpp"
#include "softservo/error.hpp"

#include <algorithm>

namespace softservo::host {

std::shared_ptr<PickWindow> open_pick_window(const Registry& registry) {
  if (!has_graphical_session())
    throw Error(
        "--pick needs a graphical session (DISPLAY is not set); give the tracker `initial_points = [[u, v], ...]` "
        "or let it find the markers in the first frame");
  const RegisteredComponent& c = registry.get(kPickWindowComponent, Kind::Observer);
  Context ctx;
  ctx.instance = "--pick";
  for (const auto& spec : c.info.params)
    if (spec.default_value()) ctx.params.set(spec.name(), *spec.default_value());
  ctx.params.set("title", std::string("softservo: pick the initial points"));
  auto window = std::dynamic_pointer_cast<PickWindow>(registry.create(c, ctx));
  if (!window)
    throw PluginError(c.info.name + " (" + c.library_path + ") is no PickWindow: --pick has no window to show");
  return window;
}

int points_to_pick(const Pipeline& p) {
  const int k = p.tracker->point_count();
  if (k > 0) return k;
  int highest = -1;
  for (const auto& f : p.features)
    for (int i : f.points) highest = std::max(highest, i);
  return highest + 1;
}

std::optional<std::string> pick_initial_points(const PipelineConfig& cfg, Pipeline& p, PickWindow& window) {
  if (!p.camera) throw Error("--pick needs a [camera]: there is no image to click on");
  const auto& specs = cfg.tracker.component->info.params;
  if (std::none_of(specs.begin(), specs.end(), [](const ParamSpec& s) { return s.name() == "initial_points"; }))
    throw Error("--pick: the tracker " + cfg.tracker.plugin + " takes no `initial_points`");
  const int k = points_to_pick(p);
  p.camera->start();
  if (p.world) p.world->start();
  Frame first;
  if (!p.camera->grab(0.0, first) || first.image.empty()) throw Error("--pick: the camera gave no first frame");
  const auto points = pick_points(first.image.clone(), k, window);
  if (!points) return std::nullopt;
  return initial_points_override(*points);
}

}  // namespace softservo::host
