#include "run/pipeline.hpp"

#include "config/per_coordinate_check.hpp"
#include "config/safety_limits_check.hpp"
#include "plugin/registry.hpp"
#include "run/robot_limits.hpp"

#include "softservo/angles.hpp"
#include "util/messages.hpp"

#include <cmath>

namespace softservo::host {

namespace {

Context context_for(const PipelineConfig& cfg, const RunContext& run, const ComponentConfig& c, World* world, int m,
                    int n = 0) {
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
  ctx.robot_dim = n;
  return ctx;
}

// The estimator, controller and observers (the kinds built with n) learn
// which η coordinates are angles, for the differences of η they take.
Context context_for(const PipelineConfig& cfg, const RunContext& run, const ComponentConfig& c, World* world,
                    const Pipeline& p) {
  Context ctx = context_for(cfg, run, c, world, p.m, p.n);
  ctx.eta_periods = p.periods;
  return ctx;
}

// The periods a feature declares for its block (softservo/angles.hpp), or
// zeros for one that declares none (every feature built before that minor).
void read_periods(const FeatureSlot& slot, const ComponentConfig& f, Vector& periods) {
  const auto* angles = dynamic_cast<const AngleCoordinates*>(slot.feature.get());
  for (int j = 0; j < slot.dim; ++j) {
    const double period = angles ? angles->period(j) : 0.0;
    if (!std::isfinite(period) || period < 0.0)
      throw LocatedError(f.where, "[" + f.table + "] (" + f.plugin + ") declares period " + std::to_string(period) +
                                      " for its coordinate " + std::to_string(j) +
                                      "; a period is 0 (no angle) or positive (2π for an angle)");
    periods(slot.offset + j) = period;
  }
}

// Makes the component, turning a ConfigError into file:line:col of its key.
// A component given the world keeps it alive (sim components use it until
// they are destroyed, and a caller may hold a robot longer than the pipeline).
//
// A plugin built before API minor 9 knew only square Â: its estimator,
// controller or observer would size x and u by m. It is refused for m ≠ n
// (it keeps running every m = n task unchanged).
template <class T>
std::shared_ptr<T> make(const Registry& registry, const ComponentConfig& c, const Context& ctx,
                        const std::shared_ptr<World>& world = nullptr) {
  constexpr std::uint32_t kFirstMinorWithRobotDim = 9;
  if (ctx.robot_dim > 0 && ctx.robot_dim != ctx.task_dim && c.component->descriptor.api_minor < kFirstMinorWithRobotDim)
    throw LocatedError(
        c.where, "[" + c.table + "] (" + c.plugin + ") was built for SDK API minor " +
                     std::to_string(c.component->descriptor.api_minor) +
                     ", which knows only square Jacobians (m = n); this task has m = " + std::to_string(ctx.task_dim) +
                     " > n = " + std::to_string(ctx.robot_dim) + ": rebuild the plugin against this SDK");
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

  // A component of the pipeline's world, with the task dimension m and the
  // robot dimension n (0 for the kinds built before they are known).
  template <class T>
  std::shared_ptr<T> make_with_world(const ComponentConfig& c, int m) const {
    return make<T>(registry, c, context_for(cfg, run, c, p.world.get(), m), p.world);
  }
  // One that needs m, n and the periods of η (estimator, controller, observers).
  template <class T>
  std::shared_ptr<T> make_for_task(const ComponentConfig& c) const {
    return make<T>(registry, c, context_for(cfg, run, c, p.world.get(), p), p.world);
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
  p.periods = Vector::Zero(p.m);
  for (std::size_t i = 0; i < cfg.features.size(); ++i) {
    for (int j = 0; j < p.features[i].dim; ++j) p.target(p.features[i].offset + j) = cfg.features[i].target[j];
    read_periods(p.features[i], cfg.features[i], p.periods);
  }

  check_per_coordinate(cfg, p.m, 0);
  const auto& tol = cfg.task.tolerance;
  p.tolerance =
      tol.size() == 1 ? Vector(Vector::Constant(p.m, tol[0])) : Vector(Eigen::Map<const Vector>(tol.data(), p.m));
}

// The robots' DOFs stack into x: n coordinates, n ≤ m. The estimator and
// the controller need n, so the robots are made just before them (their
// place in the kinds table only orders their log columns and listings).
void build_robots(Builder& b) {
  const PipelineConfig& cfg = b.cfg;
  Pipeline& p = b.p;
  if (!p.robots.empty() || cfg.robots.empty()) return;
  for (const auto& r : cfg.robots) {
    RobotSlot slot;
    slot.table = r.table;
    slot.robot = b.make_with_world<Robot>(r, p.m);
    slot.offset = p.n;
    slot.dof = slot.robot->dof();
    p.n += slot.dof;
    p.robots.push_back(std::move(slot));
  }
  if (p.n > p.m || p.n <= 0) {
    std::string detail;
    for (const auto& r : p.robots)
      detail += (detail.empty() ? "" : " + ") + std::to_string(r.dof) + " (" + r.table + ")";
    std::string fdetail;
    for (const auto& f : p.features)
      fdetail += (fdetail.empty() ? "" : " + ") + std::to_string(f.dim) + " (" + f.table + ")";
    const std::string why = p.n <= 0 ? "the robots must have at least one coordinate"
                                     : "more robot axes than feature values (a redundant robot) is not supported";
    throw LocatedError(cfg.robots.front().where, "the features give m = " + std::to_string(p.m) +
                                                     " values but the robots have n = " + std::to_string(p.n) +
                                                     " coordinates; " + why + " (features: " + fdetail +
                                                     "; robots: " + detail + ")");
  }
  check_per_coordinate(cfg, p.m, p.n);
  check_safety_limits(cfg, p.n);
  for (const auto& w : unbounded_robots(cfg, p)) print_warning(w);
}

void build_kind(KindTag<Estimator>, Builder& b) {
  build_robots(b);
  Context ctx = context_for(b.cfg, b.run, b.cfg.estimator, b.p.world.get(), b.p);
  ctx.identifying = b.purpose == BuildPurpose::Identify;
  b.p.estimator = make<Estimator>(b.registry, b.cfg.estimator, ctx, b.p.world);
}

void build_kind(KindTag<Controller>, Builder& b) {
  build_robots(b);
  b.p.controller = b.make_for_task<Controller>(b.cfg.controller);
}

void build_kind(KindTag<Robot>, Builder& b) { build_robots(b); }

void build_kind(KindTag<Observer>, Builder& b) {
  for (const auto& o : b.cfg.observers)
    b.p.observers.push_back(ObserverSlot{o.table, o.plugin, b.make_for_task<Observer>(o)});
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
