// What one control cycle of each shape task costs in the quasi-static solve,
// from its parts: the task's own body (its [world] table, resolved as the
// host resolves it), the cost of one numeric refactorisation (assembly and
// LDLᵀ) and of a step through the kept factorisation (a fixed part plus one
// per Newton iteration: a back-substitution, the contact's correction and a
// residual; fitted over 200 lift steps), and how many iterations and
// refactorisations a whole run takes per cycle (its world.log columns).
// Their sum is the solver's share of a cycle; a 20× real-time goal gives
// period / 20 for the whole cycle. Printed, never asserted; compare the
// ratios within one run.
#include "config/document.hpp"
#include "plugin/registry.hpp"
#include "report/run_data.hpp"
#include "run/loop.hpp"
#include "sim/world.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <numeric>
#include <string>
#include <vector>

#include <unistd.h>

using namespace softservo::host;
using SteadyClock = std::chrono::steady_clock;

namespace {

double since_us(SteadyClock::time_point a) {
  return std::chrono::duration<double, std::micro>(SteadyClock::now() - a).count();
}

// A whole run's Newton iterations and refactorisations per cycle, from a
// logged run (not timed: the log's grasp forces cost a gradient per cycle).
struct PerCycle {
  long cycles = 0;
  double iterations = 0, factorisations = 0;
};
PerCycle counts_per_cycle(const Registry& registry, const std::string& path) {
  auto logged = ConfigDocument::load(path, {"world.log=true"}).resolve(registry);
  const auto dir = std::filesystem::temp_directory_path() / ("bench_shape_solver_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  PerCycle c;
  {
    auto p = Pipeline::build(logged, registry);
    RunOptions opt;
    opt.out_dir = dir.string();
    opt.quiet = true;
    c.cycles = run_pipeline(p, logged, opt).cycles;
  }
  const RunData run = load_run(dir.string());
  const auto& its = run.col("world.sim_iterations");
  const auto& facts = run.col("world.sim_factorizations");
  c.iterations = std::accumulate(its.begin(), its.end(), 0.0) / c.cycles;
  c.factorisations = std::accumulate(facts.begin(), facts.end(), 0.0) / c.cycles;
  std::filesystem::remove_all(dir);
  return c;
}

// Wall time per cycle of an unlogged run, best of 3 (the least disturbed).
double best_wall_per_cycle_us(const Registry& registry, const PipelineConfig& cfg) {
  double best = 1e300;
  for (int k = 0; k < 3; ++k) {
    auto p = Pipeline::build(cfg, registry);
    RunOptions opt;
    opt.quiet = true;
    const auto r = run_pipeline(p, cfg, opt);
    best = std::min(best, 1e6 * r.wall_time_s / r.cycles);
  }
  return best;
}

// The solver's kernels on a task's body at its start.
struct Kernels {
  double factorisation_us = 0;  // one refactorisation: assembly and LDLᵀ
  double step_us = 0;           // what every step costs (constrained nodes placed, prediction, its residual)
  double iteration_us = 0;      // one Newton iteration (back-substitution, contact correction, residual)
  std::size_t steps = 0;        // lift steps that kept the factorisation
  double iterations_per_step = 0;
};
Kernels time_kernels(sim::ElasticBody& body) {
  Kernels k;
  const Eigen::VectorXd x0 = body.positions();
  constexpr int kFactorisations = 10;
  auto a = SteadyClock::now();
  for (int i = 0; i < kFactorisations; ++i) body.solver().is_stable(x0);
  k.factorisation_us = since_us(a) / kFactorisations;
  // A step through a kept factorisation as step + iteration · iterations
  // (least squares): the first grasp lifted 20 µm a step (5 mm/s at 4 ms)
  // for 200 steps from the start, as a controller moves it; the steps that
  // refactorised are left out.
  body.solve();  // a fresh factorisation at x0 (is_stable drops it)
  std::vector<double> its, us;
  for (int i = 1; i <= 200; ++i) {
    Eigen::Isometry3d T = body.grasp_motion(0);
    T.translation().z() += 2e-5;
    body.set_grasp_motion(0, T);
    a = SteadyClock::now();
    const sim::SolveStats st = body.solve();
    const double t = since_us(a);
    if (st.factorizations > 0 || !st.converged) continue;
    its.push_back(st.iterations);
    us.push_back(t);
  }
  const double n = std::max<double>(1, its.size());
  double mean_its = 0, mean_us = 0, cov = 0, var = 0;
  for (std::size_t i = 0; i < its.size(); ++i) {
    mean_its += its[i] / n;
    mean_us += us[i] / n;
  }
  for (std::size_t i = 0; i < its.size(); ++i) {
    cov += (its[i] - mean_its) * (us[i] - mean_us);
    var += (its[i] - mean_its) * (its[i] - mean_its);
  }
  // When (nearly) every step took one iteration the fit cannot split the
  // two; the fixed part is then taken as 0 (all of the cost is the iterations').
  k.step_us = var > 0 ? std::max(0.0, mean_us - cov / var * mean_its) : 0.0;
  k.iteration_us = (mean_us - k.step_us) / std::max(1e-9, mean_its);
  k.steps = its.size();
  k.iterations_per_step = mean_its;
  return k;
}

void shape_task(const Registry& registry, const std::string& config) {
  const std::string path = std::string(SOFTSERVO_SOURCE_DIR) + "/" + config;
  const PerCycle c = counts_per_cycle(registry, path);
  if (c.cycles == 0) {
    std::printf("%s: the logged run took no cycle\n", config.c_str());
    return;
  }
  auto cfg = ConfigDocument::load(path).resolve(registry);
  const double wall_us = best_wall_per_cycle_us(registry, cfg);
  softservo::Context ctx;
  ctx.params = cfg.world->params;
  sim::ElasticWorld w(ctx);
  w.start();
  const Kernels k = time_kernels(w.body());

  const double period_us = 1e6 * cfg.task.period;
  const double stepping_us = k.step_us + c.iterations * k.iteration_us;
  const double refactorising_us = c.factorisations * k.factorisation_us;
  const double solver_us = stepping_us + refactorising_us;
  const auto& solver = w.body().solver();
  std::printf("%s: %d free dofs, L %ld non-zeros\n", config.c_str(), solver.free_dofs(), solver.factor_nonzeros());
  std::printf(
      "  one refactorisation %7.0f us; a step %5.1f us + %5.1f us per Newton iteration (%zu lift steps of 200 "
      "kept the factorisation, %.2f iterations each)\n",
      k.factorisation_us, k.step_us, k.iteration_us, k.steps, k.iterations_per_step);
  std::printf(
      "  per cycle (%ld cycles): %.2f iterations, %.4f refactorisations -> solver %6.1f us "
      "(%5.1f us stepping and iterating, %5.1f us refactorising)\n",
      c.cycles, c.iterations, c.factorisations, solver_us, stepping_us, refactorising_us);
  std::printf(
      "  whole cycle %6.1f us wall (best of 3, %.1fx real time); 20x allows %5.1f us: the solver alone is %.2fx "
      "that\n",
      wall_us, period_us / wall_us, period_us / 20, solver_us / (period_us / 20));
}

}  // namespace

int main() {
  Registry registry;
  registry.add_directory(SOFTSERVO_PLUGIN_DIR);
  for (const char* config : {"configs/shape/beam_s_bend.toml", "configs/shape/beam_two_grippers.toml",
                             "configs/shape/plate_edge_lift.toml", "configs/shape/plate_corner_lift.toml"})
    try {
      shape_task(registry, config);
    } catch (const std::exception& e) {
      std::printf("%s: failed: %s\n", config, e.what());
    }
  return 0;
}
