// Simulator benchmarks (printed, never asserted): one quasi-static step of
// the default mesh, one 640×480 render, the simulated speed of the default
// task's parts (sim.arm + sim.truth [+ sim.camera at its fps]) at a 4 ms
// period, and the real-time ratio of whole host runs (virtual duration /
// wall time) of the default task and of configs/shape/beam_s_bend.toml.
#include "sim/components.hpp"
#include "sim/world.hpp"
#include "sim_bench.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

using namespace softservo::sim;
using softservo::sim::bench_support::component_context;
using softservo::sim::bench_support::thread_cpu_s;
using Clock = std::chrono::steady_clock;

namespace {

struct Stats {
  double median, p99, mean;
};
Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  double s = 0;
  for (double x : v) s += x;
  return {v[v.size() / 2], v[std::min(v.size() - 1, v.size() * 99 / 100)], s / v.size()};
}

// A slow, smooth push of the default task: ~10 mm/s in x and y.
Eigen::Vector2d command(int k) {
  const double t = k * 0.004;
  return {0.010 * std::sin(0.7 * t), 0.012 * std::sin(0.5 * t + 0.3)};
}

// The camera of a task: none, frames finished by grab(), or frames drawn
// while the world steps on (softservo::DeferredPixels, as the host runs it).
enum class Frames { None, Finished, Deferred };

void task(const char* label, std::initializer_list<std::pair<const char*, softservo::Value>> world_set, Frames frames,
          int cycles) {
  ElasticWorld w(component_context(ElasticWorld::params(), nullptr, world_set));
  SimArm arm(component_context(SimArm::params(), &w));
  SimTruth truth(component_context(SimTruth::params(), &w));
  std::unique_ptr<SimCamera> cam;
  if (frames != Frames::None) cam = std::make_unique<SimCamera>(component_context(SimCamera::params(), &w));
  w.start();
  if (cam) cam->defer_pixels(frames == Frames::Deferred);
  softservo::PointSet s;
  Eigen::Vector2d x;
  arm.read(x);
  truth.init(nullptr, {0.0, x}, s);
  softservo::Frame f;
  std::vector<double> step_us;
  step_us.reserve(static_cast<std::size_t>(cycles));
  int iters = 0, facts = 0;
  const auto t0 = Clock::now();
  const double c0 = thread_cpu_s();
  for (int k = 0; k < cycles; ++k) {
    const auto a = Clock::now();
    arm.read(x);
    if (cam) cam->grab(k * 0.004, f);
    truth.track(cam ? &f : nullptr, {k * 0.004, x}, s);
    if (!arm.command(command(k), 0.004).is_ok() || !w.advance(k * 0.004, 0.004).is_ok()) {
      std::printf("%s: fault at cycle %d\n", label, k);
      return;
    }
    iters += w.body().last_stats().iterations;
    facts += w.body().last_stats().factorizations;
    step_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - a).count());
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const double cpu = thread_cpu_s() - c0;
  const Stats st = stats(step_us);
  std::printf(
      "%-44s %6d cycles: wall %7.1f us/cycle median, %7.1f p99; CPU %7.1f us/cycle mean; %.2f Newton "
      "it/cycle, %.3f factorisations/cycle; %.1fx real time (wall), %.1fx (CPU time)\n",
      label, cycles, st.median, st.p99, 1e6 * cpu / cycles, double(iters) / cycles, double(facts) / cycles,
      cycles * 0.004 / wall, cycles * 0.004 / cpu);
}

// One whole run of `config` through the host program (virtual time, its
// own output directory): the real-time ratio it reports. `runs` runs, the
// best wall time printed (the machine may be shared: the least disturbed run).
void host_run(const char* config, int runs) {
  const std::string host = std::string(SOFTSERVO_BINARY_DIR) + "/bin/softservo";
  const std::string out = (std::filesystem::temp_directory_path() / ("bench_sim_" + std::to_string(getpid()))).string();
  double best_wall = 1e9, virt = 0;
  long cycles = 0;
  bool converged = false;
  for (int k = 0; k < runs; ++k) {
    std::filesystem::remove_all(out);
    const std::string cmd =
        host + " run " + std::string(SOFTSERVO_SOURCE_DIR) + "/" + config + " --out " + out + " > /dev/null 2>&1";
    const int rc = std::system(cmd.c_str());
    std::ifstream f(out + "/summary.json");
    if (WEXITSTATUS(rc) != 0 || !f) {
      std::printf("host run %s: failed (exit %d)\n", config, WEXITSTATUS(rc));
      std::filesystem::remove_all(out);
      return;
    }
    const auto j = nlohmann::json::parse(f);
    best_wall = std::min(best_wall, j.value("wall_time_s", 1e9));
    virt = j.value("time_s", 0.0);
    cycles = j.value("cycles", 0L);
    converged = j.value("converged", false);
  }
  std::filesystem::remove_all(out);
  std::printf(
      "host run %-36s %s, %.3f s virtual (%ld cycles) in %.3f s wall (best of %d): %.1fx real time (wall), "
      "%.1f us/cycle\n",
      config, converged ? "converged" : "NOT converged", virt, cycles, best_wall, runs, virt / best_wall,
      1e6 * best_wall / std::max(1L, cycles));
}

}  // namespace

int main() {
  {
    ElasticWorld w(WorldConfig{});
    std::printf("default mesh: %d nodes, %d tetrahedra, %d free dofs\n", w.body().node_count(),
                w.body().mesh().tet_count(), w.body().solver().free_dofs());
  }
  // One quasi-static step: the grasp moves by 40 µm (10 mm/s × 4 ms).
  // `steps` such steps of a started world: wall-clock stats, and the mean CPU time in us.
  auto time_steps = [](ElasticWorld& w, int steps, double& cpu_us) {
    std::vector<double> us;
    const double c0 = thread_cpu_s();
    for (int k = 1; k <= steps; ++k) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translation() = Eigen::Vector3d(4e-5 * k * 0.25, 4e-5 * k * 0.3, 0);
      w.body().set_grasp_motion(0, T);
      const auto a = Clock::now();
      w.body().solve();
      us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - a).count());
    }
    cpu_us = 1e6 * (thread_cpu_s() - c0) / steps;
    return stats(us);
  };
  for (const char* tangent : {"adaptive", "always"}) {
    ElasticWorld w(component_context(ElasticWorld::params(), nullptr, {{"solver.tangent", std::string(tangent)}}));
    w.start();
    double cpu_us = 0;
    const Stats st = time_steps(w, 1000, cpu_us);
    std::printf("quasi-static step, tangent=%-8s          wall %7.1f us median, %7.1f p99; CPU %7.1f us mean\n",
                tangent, st.median, st.p99, cpu_us);
  }
  // The same step with quadratic tetrahedra on the default cells.
  {
    ElasticWorld w(component_context(ElasticWorld::params(), nullptr, {{"object.element", std::string("tet10")}}));
    w.start();
    double cpu_us = 0;
    const Stats st = time_steps(w, 300, cpu_us);
    std::printf("quasi-static step, tet10 (%d free dofs)   wall %7.1f us median, %7.1f p99; CPU %7.1f us mean\n",
                w.body().solver().free_dofs(), st.median, st.p99, cpu_us);
  }
  // Large deformation: compression to 50 % of the length in the controller's
  // 40 µm steps (buckles near 42 mm: those steps are walked by
  // continuation), and a 30 mm push in one step.
  {
    ElasticWorld w(WorldConfig{});
    w.start();
    std::vector<double> us;
    int continued = 0, substeps = 0;
    const double c0 = thread_cpu_s();
    for (int k = 1; k <= 1250; ++k) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translation().x() = 4e-5 * k;
      w.body().set_grasp_motion(0, T);
      const auto a = Clock::now();
      const SolveStats s = w.body().solve();
      us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - a).count());
      if (!s.converged) std::printf("compression: fault at %.2f mm\n", 0.04 * k);
      continued += s.substeps > 1;
      substeps += s.substeps;
    }
    const Stats st = stats(us);
    std::printf(
        "compression to 50 %%, 40 um steps            wall %7.1f us median, %7.1f p99, %7.1f max; CPU %7.1f "
        "us mean; %d steps by continuation (%d sub-steps in all)\n",
        st.median, st.p99, us.empty() ? 0.0 : *std::max_element(us.begin(), us.end()),
        1e6 * (thread_cpu_s() - c0) / 1250, continued, substeps);
    ElasticWorld j(WorldConfig{});
    j.start();
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation().x() = 0.03;
    j.body().set_grasp_motion(0, T);
    const auto a = Clock::now();
    const double c1 = thread_cpu_s();
    const SolveStats s = j.body().solve();
    std::printf(
        "30 mm push in one step (continuation)        wall %7.1f ms, CPU %7.1f ms; %s, %d sub-steps, %d "
        "Newton iterations\n",
        std::chrono::duration<double, std::milli>(Clock::now() - a).count(), 1e3 * (thread_cpu_s() - c1),
        s.converged ? "converged" : "FAILED", s.substeps, s.iterations);
  }
  // One render, on one thread and as two bands (the CPU column is the calling thread's share).
  for (bool color : {false, true})
    for (std::int64_t threads : {1, 2}) {
      ElasticWorld w(component_context(ElasticWorld::params(), nullptr,
                                       {{"camera.color", color}, {"camera.render_threads", threads}}));
      SimArm arm(component_context(SimArm::params(), &w));
      w.start();
      cv::Mat img;
      std::vector<double> us;
      const double c0 = thread_cpu_s();
      for (int k = 0; k < 100; ++k) {
        const auto a = Clock::now();
        w.render(img);
        us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - a).count());
      }
      const Stats st = stats(us);
      std::printf("render %dx%d %-4s %d thread%s                wall %7.1f us median, %7.1f p99; CPU %7.1f us mean\n",
                  img.cols, img.rows, color ? "BGR" : "grey", static_cast<int>(threads), threads > 1 ? "s" : " ",
                  st.median, st.p99, 1e4 * (thread_cpu_s() - c0));
    }
  // The default task, 60 s of virtual time.
  task("task: sim.arm + sim.truth", {}, Frames::None, 15000);
  task("task: sim.arm + sim.truth + sim.camera 30 fps", {}, Frames::Finished, 15000);
  task("task: as above, frames deferred", {}, Frames::Deferred, 15000);
  task("task: as above, tangent=always", {{"solver.tangent", std::string("always")}}, Frames::Deferred, 5000);
  // Whole pipelines through the host: the default task (goal 50x) and every shape task (goal 20x).
  host_run("configs/sim_point_2dof.toml", 5);
  for (const char* shape :
       {"configs/shape/beam_s_bend.toml", "configs/shape/beam_two_grippers.toml", "configs/shape/plate_edge_lift.toml",
        "configs/shape/plate_corner_lift.toml", "configs/shape/contour_beam_s_bend.toml",
        "configs/shape/contour_sheet_corner_lift.toml", "configs/shape/contour_sponge_squeeze.toml"})
    host_run(shape, 3);
  return 0;
}
