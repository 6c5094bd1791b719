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

// What building one kind needs, and the pipeline built so far.
struct Builder {
  const PipelineConfig& cfg;
  const Registry& registry;
  BuildPurpose purpose;
  const RunContext& run;
  Pipeline& p;

  // A component of the pipeline's world, with the task dimension m (0 for
  // the kinds built before m is known).
  template <class T>
  std::shared_ptr<T> make_with_world(const ComponentConfig& c, int m) const {
    return make<T>(registry, c, context_for(cfg, run, c, p.world.get(), m), p.world);
  }
};

// How each kind is built, in the kinds table's order.
void build_kind(KindTag<World>, Builder& b) {
  if (b.cfg.world)
    b.p.world = make<World>(b.registry, *b.cfg.world, context_for(b.cfg, b.run, *b.cfg.world, nullptr, 0));
}

void build_kind(KindTag<Camera>, Builder& b) {
  if (b.cfg.camera) b.p.camera = b.make_with_world<Camera>(*b.cfg.camera, 0);
}

void build_kind(KindTag<Tracker>, Builder& b) { b.p.tracker = b.make_with_world<Tracker>(b.cfg.tracker, 0); }

// The features fix m: their blocks' dimensions add up to it. Everything
// given per coordinate is checked against m here, before anything that
// needs m is built.
void build_kind(KindTag<Feature>, Builder& b) {
  const PipelineConfig& cfg = b.cfg;
  Pipeline& p = b.p;
  for (const auto& f : cfg.features) {
    Context ctx = context_for(cfg, b.run, f, p.world.get(), 0);
    ctx.feature_points = static_cast<int>(f.points.size());
    FeatureSlot slot;
    slot.table = f.table;
    slot.feature_name = f.plugin;
    slot.feature = make<Feature>(b.registry, f, ctx, p.world);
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
}

void build_kind(KindTag<Estimator>, Builder& b) {
  Context ctx = context_for(b.cfg, b.run, b.cfg.estimator, b.p.world.get(), b.p.m);
  ctx.identifying = b.purpose == BuildPurpose::Identify;
  b.p.estimator = make<Estimator>(b.registry, b.cfg.estimator, ctx, b.p.world);
}

void build_kind(KindTag<Controller>, Builder& b) {
  b.p.controller = b.make_with_world<Controller>(b.cfg.controller, b.p.m);
}

// The robots' DOFs stack into x, which must have m coordinates: the
// deformation Jacobian is square.
void build_kind(KindTag<Robot>, Builder& b) {
  const PipelineConfig& cfg = b.cfg;
  Pipeline& p = b.p;
  int dofs = 0;
  for (const auto& r : cfg.robots) {
    RobotSlot slot;
    slot.table = r.table;
    slot.robot = b.make_with_world<Robot>(r, p.m);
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
}

void build_kind(KindTag<Observer>, Builder& b) {
  for (const auto& o : b.cfg.observers)
    b.p.observers.push_back(ObserverSlot{o.table, o.plugin, b.make_with_world<Observer>(o, b.p.m)});
}

// The components of each kind, with their tables.
template <class I>
void add_single(const std::shared_ptr<I>& c, std::vector<PipelineComponent>& out) {
  if (c) out.push_back({std::string(KindTag<I>::row.table), c.get()});
}
void collect(KindTag<World>, const Pipeline& p, std::vector<PipelineComponent>& out) { add_single(p.world, out); }
void collect(KindTag<Camera>, const Pipeline& p, std::vector<PipelineComponent>& out) { add_single(p.camera, out); }
void collect(KindTag<Tracker>, const Pipeline& p, std::vector<PipelineComponent>& out) { add_single(p.tracker, out); }
void collect(KindTag<Feature>, const Pipeline& p, std::vector<PipelineComponent>& out) {
  for (const auto& f : p.features) out.push_back({f.table, f.feature.get()});
}
void collect(KindTag<Estimator>, const Pipeline& p, std::vector<PipelineComponent>& out) {
  add_single(p.estimator, out);
}
void collect(KindTag<Controller>, const Pipeline& p, std::vector<PipelineComponent>& out) {
  add_single(p.controller, out);
}
void collect(KindTag<Robot>, const Pipeline& p, std::vector<PipelineComponent>& out) {
  for (const auto& r : p.robots) out.push_back({r.table, r.robot.get()});
}
void collect(KindTag<Observer>, const Pipeline& p, std::vector<PipelineComponent>& out) {
  for (const auto& o : p.observers) out.push_back({o.table, o.observer.get()});
}

}  // namespace

Pipeline Pipeline::build(const PipelineConfig& cfg, const Registry& registry, BuildPurpose purpose,
                         const RunContext& run) {
  Pipeline p;
  Builder b{cfg, registry, purpose, run, p};
  for_each_kind([&](auto tag) { build_kind(tag, b); });
  return p;
}

std::vector<PipelineComponent> Pipeline::components() const {
  std::vector<PipelineComponent> out;
  for_each_kind([&](auto tag) { collect(tag, *this, out); });
  return out;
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
