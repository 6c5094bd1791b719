#include "run/pipeline.hpp"

#include "config/per_coordinate_check.hpp"
#include "config/safety_limits_check.hpp"
#include "plugin/registry.hpp"

namespace softservo::host {

namespace {

Context context_for(const PipelineConfig& cfg, const RunContext& run, const ComponentConfig& c, World* world, int m) {
  Context ctx;
  ctx.params = c.params;
  ctx.instance = c.table;
  ctx.base_dir = cfg.base_dir;
  ctx.period = cfg.task.period;
  ctx.seed = cfg.task.seed;
  ctx.world = world;
  ctx.task_dim = m;
  ctx.clock = run.clock;
  ctx.out_dir = run.out_dir;
  return ctx;
}

// Makes the component, turning a ConfigError into file:line:col of its key.
// A component given the world keeps it alive (sim components use it until
// they are destroyed, and a caller may hold a robot longer than the pipeline).
template <class T>
std::shared_ptr<T> make(const Registry& registry, const ComponentConfig& c, const Context& ctx,
                        const std::shared_ptr<World>& world = nullptr) {
  try {
    return registry.create_as<T>(*c.component, ctx, world);
  } catch (const ConfigError& e) {
    throw LocatedError(c.locate(e.key()), "[" + c.table + "] (" + c.plugin + ") " + e.key() + ": " + e.what());
  }
}

}  // namespace

Pipeline Pipeline::build(const PipelineConfig& cfg, const Registry& registry, BuildPurpose purpose,
                         const RunContext& run) {
  Pipeline p;
  if (cfg.world) p.world = make<World>(registry, *cfg.world, context_for(cfg, run, *cfg.world, nullptr, 0));
  World* w = p.world.get();
  if (cfg.camera) p.camera = make<Camera>(registry, *cfg.camera, context_for(cfg, run, *cfg.camera, w, 0), p.world);
  p.tracker = make<Tracker>(registry, cfg.tracker, context_for(cfg, run, cfg.tracker, w, 0), p.world);

  for (const auto& f : cfg.features) {
    Context ctx = context_for(cfg, run, f, w, 0);
    ctx.feature_points = static_cast<int>(f.points.size());
    FeatureSlot slot;
    slot.table = f.table;
    slot.feature_name = f.plugin;
    slot.feature = make<Feature>(registry, f, ctx, p.world);
    slot.points = f.points;
    slot.offset = p.m;
    slot.dim = slot.feature->dimension();
    if (slot.dim <= 0)
      throw LocatedError(f.where, "[" + f.table + "] (" + f.plugin + ") reports dimension " + std::to_string(slot.dim));
    if (static_cast<int>(f.target.size()) != slot.dim)
      throw LocatedError(f.locate("target"), "[" + f.table + "] target has " + std::to_string(f.target.size()) +
                                                 " values, but " + f.plugin + " has dimension " +
                                                 std::to_string(slot.dim));
    slot.s_local = Vector::Zero(2 * static_cast<int>(f.points.size()));
    slot.jac = Matrix::Zero(slot.dim, slot.s_local.size());
    p.m += slot.dim;
    p.features.push_back(std::move(slot));
  }
  p.target.resize(p.m);
  for (std::size_t i = 0; i < cfg.features.size(); ++i)
    for (int j = 0; j < p.features[i].dim; ++j) p.target(p.features[i].offset + j) = cfg.features[i].target[j];

  check_per_coordinate(cfg, p.m);
  check_safety_limits(cfg, p.m);
  const auto& tol = cfg.task.tolerance;
  p.tolerance =
      tol.size() == 1 ? Vector(Vector::Constant(p.m, tol[0])) : Vector(Eigen::Map<const Vector>(tol.data(), p.m));

  Context estimator_ctx = context_for(cfg, run, cfg.estimator, w, p.m);
  estimator_ctx.identifying = purpose == BuildPurpose::Identify;
  p.estimator = make<Estimator>(registry, cfg.estimator, estimator_ctx, p.world);
  p.controller = make<Controller>(registry, cfg.controller, context_for(cfg, run, cfg.controller, w, p.m), p.world);

  int dofs = 0;
  for (const auto& r : cfg.robots) {
    RobotSlot slot;
    slot.table = r.table;
    slot.robot = make<Robot>(registry, r, context_for(cfg, run, r, w, p.m), p.world);
    slot.offset = dofs;
    slot.dof = slot.robot->dof();
    dofs += slot.dof;
    p.robots.push_back(std::move(slot));
  }
  if (dofs != p.m) {
    std::string detail;
    for (const auto& r : p.robots)
      detail += (detail.empty() ? "" : " + ") + std::to_string(r.dof) + " (" + r.table + ")";
    std::string fdetail;
    for (const auto& f : p.features)
      fdetail += (fdetail.empty() ? "" : " + ") + std::to_string(f.dim) + " (" + f.table + ")";
    throw LocatedError(cfg.robots.front().where, "the robots give " + std::to_string(dofs) + " DOF [" + detail +
                                                     "] but the features give m = " + std::to_string(p.m) + " [" +
                                                     fdetail + "]; the deformation Jacobian must be square");
  }
  for (const auto& o : cfg.observers)
    p.observers.push_back(
        ObserverSlot{o.table, o.plugin, make<Observer>(registry, o, context_for(cfg, run, o, w, p.m), p.world)});
  return p;
}

void Pipeline::check_points(const PipelineConfig& cfg, int k) const {
  for (std::size_t i = 0; i < features.size(); ++i)
    for (int idx : features[i].points)
      if (idx >= k)
        throw LocatedError(cfg.features[i].locate("points"), "[" + features[i].table + "] uses point " +
                                                                 std::to_string(idx) + ", but the tracker (" +
                                                                 cfg.tracker.plugin + ") has " + std::to_string(k) +
                                                                 " points (indices 0.." + std::to_string(k - 1) + ")");
}

}  // namespace softservo::host
