// What one control cycle of each shape task costs in the quasi-static solve,
// from its parts: the task's own body (its [world] table, resolved as the
// host resolves it), the cost of one numeric refactorisation (assembly and
// LDLᵀ) and of a step through the kept factorisation (a fixed part plus one
// per Newton iteration: a back-substitution, the contact's correction and a
// residual; fitted over 200 lift steps), and how many iterations and
// refactorisations a whole run takes per cycle (its world.log columns).
// Their sum is the solver's share of a cycle; a 20× real-time goal gives
// period / 20 for the whole cycle. The whole runs are timed twice: wall
// clock, and the CPU time of the loop thread alone (what a cycle costs the
// loop when the second core is free for the camera's renders); on a shared
// machine the second is the steadier. Arguments are --set overrides
// applied to every task (e.g. world.solver.tangent=always); arguments ending in .toml
// pick the tasks. Printed,
// never asserted; compare the ratios within one run.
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

#include <time.h>
#include <unistd.h>

using namespace softservo::host;
using SteadyClock = std::chrono::steady_clock;

namespace {

double since_us(SteadyClock::time_point a) {
  return std::chrono::duration<double, std::micro>(SteadyClock::now() - a).count();
}

double thread_cpu_s();
// CPU time of this thread since t0 (thread_cpu_s()), µs.
double cpu_since_us(double t0) { return 1e6 * (thread_cpu_s() - t0); }

// A whole run's Newton iterations and refactorisations per cycle, from a
// logged run (not timed: the log's grasp forces cost a gradient per cycle).
struct PerCycle {
  long cycles = 0;
  double iterations = 0, factorisations = 0;
};
PerCycle counts_per_cycle(const Registry& registry, const std::string& path, std::vector<std::string> sets) {
  sets.emplace_back("world.log=true");
  auto logged = ConfigDocument::load(path, sets).resolve(registry);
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

double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Wall time and the loop thread's CPU time per cycle of an unlogged run,
// each the best of 3 (the least disturbed).
struct CycleCost {
  double wall_us = 1e300, cpu_us = 1e300;
};
CycleCost best_per_cycle_us(const Registry& registry, const PipelineConfig& cfg) {
  CycleCost best;
  for (int k = 0; k < 3; ++k) {
    auto p = Pipeline::build(cfg, registry);
    RunOptions opt;
    opt.quiet = true;
    const double cpu0 = thread_cpu_s();
    const auto r = run_pipeline(p, cfg, opt);
    const double cpu = thread_cpu_s() - cpu0;
    best.wall_us = std::min(best.wall_us, 1e6 * r.wall_time_s / r.cycles);
    best.cpu_us = std::min(best.cpu_us, 1e6 * cpu / r.cycles);
  }
  return best;
}

// The solver's kernels on a task's body at its start, as the loop thread's
// CPU time (on a shared machine wall clock counts the other jobs' time).
struct Kernels {
  double factorisation_us = 0;  // one refactorisation: assembly and LDLᵀ
  double gradient_us = 0;       // one evaluation of every element's forces (a residual's main part)
  double step_us = 0;           // what every step costs (constrained nodes placed, prediction, its residual)
  double iteration_us = 0;      // one Newton iteration (back-substitution, contact correction, residual)
  std::size_t steps = 0;        // lift steps that kept the factorisation
  double iterations_per_step = 0;
  // The 200 lift steps whole (refactorisations included): loop-thread CPU
  // and wall per step, and their factorisations.
  double lift_cpu_us = 0, lift_wall_us = 0;
  long lift_factorisations = 0;
};
Kernels time_kernels(softservo::sim::ElasticBody& body) {
  Kernels k;
  const Eigen::VectorXd x0 = body.positions();
  constexpr int kFactorisations = 10;
  double c0 = thread_cpu_s();
  for (int i = 0; i < kFactorisations; ++i) body.solver().is_stable(x0);
  k.factorisation_us = cpu_since_us(c0) / kFactorisations;
  Eigen::VectorXd g(x0.size());
  constexpr int kGradients = 50;
  c0 = thread_cpu_s();
  for (int i = 0; i < kGradients; ++i) body.solver().energy_gradient(x0, g);
  k.gradient_us = cpu_since_us(c0) / kGradients;
  // A step through a kept factorisation as step + iteration · iterations
  // (least squares): the first grasp lifted 20 µm a step (5 mm/s at 4 ms)
  // for 200 steps from the start, as a controller moves it; the steps that
  // refactorised are left out.
  body.solve();  // a fresh factorisation at x0 (is_stable drops it)
  std::vector<double> its, us;
  const long total0 = body.solver().factorizations_total();
  const double cpu0 = thread_cpu_s();
  const auto lift0 = SteadyClock::now();
  for (int i = 1; i <= 200; ++i) {
    Eigen::Isometry3d T = body.grasp_motion(0);
    T.translation().z() += 2e-5;
    body.set_grasp_motion(0, T);
    const double t0 = thread_cpu_s();
    const softservo::sim::SolveStats st = body.solve();
    const double t = cpu_since_us(t0);
    if (st.factorizations > 0 || !st.converged) continue;
    its.push_back(st.iterations);
    us.push_back(t);
  }
  k.lift_cpu_us = 1e6 * (thread_cpu_s() - cpu0) / 200;
  k.lift_wall_us = since_us(lift0) / 200;
  k.lift_factorisations = body.solver().factorizations_total() - total0;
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

void shape_task(const Registry& registry, const std::string& config, const std::vector<std::string>& sets) {
  const std::string path = std::string(SOFTSERVO_SOURCE_DIR) + "/" + config;
  const PerCycle c = counts_per_cycle(registry, path, sets);
  if (c.cycles == 0) {
    std::printf("%s: the logged run took no cycle\n", config.c_str());
    return;
  }
  auto cfg = ConfigDocument::load(path, sets).resolve(registry);
  const CycleCost cost = best_per_cycle_us(registry, cfg);
  softservo::Context ctx;
  ctx.params = cfg.world->params;
  softservo::sim::ElasticWorld w(ctx);
  w.start();
  const Kernels k = time_kernels(w.body());

  const double period_us = 1e6 * cfg.task.period;
  const double stepping_us = k.step_us + c.iterations * k.iteration_us;
  const double refactorising_us = c.factorisations * k.factorisation_us;
  const double solver_us = stepping_us + refactorising_us;
  const auto& solver = w.body().solver();
  std::printf("%s: %d free dofs, L %ld non-zeros\n", config.c_str(), solver.free_dofs(), solver.factor_nonzeros());
  std::printf(
      "  one refactorisation %7.0f us; all the elements' forces %5.1f us; a step %5.1f us + %5.1f us per Newton "
      "iteration (%zu lift steps of 200 "
      "kept the factorisation, %.2f iterations each)\n",
      k.factorisation_us, k.gradient_us, k.step_us, k.iteration_us, k.steps, k.iterations_per_step);
  std::printf(
      "  the 200 lift steps whole: %6.1f us CPU of the loop thread, %6.1f us wall per step; %ld factorisations\n",
      k.lift_cpu_us, k.lift_wall_us, k.lift_factorisations);
  std::printf(
      "  per cycle (%ld cycles): %.2f iterations, %.4f refactorisations -> solver %6.1f us "
      "(%5.1f us stepping and iterating, %5.1f us refactorising)\n",
      c.cycles, c.iterations, c.factorisations, solver_us, stepping_us, refactorising_us);
  std::printf(
      "  whole cycle %6.1f us wall (best of 3, %.1fx real time), loop thread %6.1f us CPU (%.1fx real time); 20x "
      "allows %5.1f us: the solver alone is %.2fx that (its share of the loop thread's CPU %.0f %%)\n",
      cost.wall_us, period_us / cost.wall_us, cost.cpu_us, period_us / cost.cpu_us, period_us / 20,
      solver_us / (period_us / 20), 100.0 * std::min(1.0, solver_us / cost.cpu_us));
}

}  // namespace

int main(int argc, char** argv) {
  // Arguments naming a .toml pick the tasks (default: every shape task); the others are --set overrides.
  std::vector<std::string> sets, configs;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    (a.ends_with(".toml") ? configs : sets).push_back(a);
  }
  if (configs.empty())
    configs = {"configs/shape/beam_s_bend.toml",           "configs/shape/beam_two_grippers.toml",
               "configs/shape/plate_edge_lift.toml",       "configs/shape/plate_corner_lift.toml",
               "configs/shape/contour_beam_s_bend.toml",   "configs/shape/contour_sheet_corner_lift.toml",
               "configs/shape/contour_sponge_squeeze.toml"};
  Registry registry;
  registry.add_directory(SOFTSERVO_PLUGIN_DIR);
  for (const std::string& config : configs) try {
      shape_task(registry, config, sets);
    } catch (const std::exception& e) {
      std::printf("%s: failed: %s\n", config.c_str(), e.what());
    }
  return 0;
}
