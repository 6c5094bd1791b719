// The renderer alone (printed, never asserted): frames per second of the
// default task's 640×480 render (the default world with its arm, the object
// pushed 4 mm as the task does early on), grey on one thread, grey as two
// bands, and BGR on one thread. A few seconds in all, so that two builds of
// the rasteriser can be run one after the other and compared.
#include "sim/components.hpp"
#include "sim/world.hpp"
#include "sim_bench.hpp"

#include <opencv2/core/mat.hpp>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <utility>

using namespace softservo::sim;
using softservo::sim::bench_support::component_context;
using softservo::sim::bench_support::thread_cpu_s;
using Clock = std::chrono::steady_clock;

namespace {

void bench(const char* what, bool color, std::int64_t threads, int frames) {
  ElasticWorld w(component_context(ElasticWorld::params(), nullptr,
                                   {{"camera.color", color}, {"camera.render_threads", threads}}));
  SimArm arm(component_context(SimArm::params(), &w));
  w.start();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.003, 0.0025, 0);
  w.body().set_grasp_motion(0, T);
  w.body().solve();
  cv::Mat img;
  w.render(img);  // first frame: the cached layer of resting boxes
  const auto a = Clock::now();
  const double c0 = thread_cpu_s();
  for (int k = 0; k < frames; ++k) w.render(img);
  const double wall = std::chrono::duration<double>(Clock::now() - a).count();
  const double cpu = thread_cpu_s() - c0;
  std::printf("render %dx%d %-22s %7.1f frames/s wall, %7.1f frames/s of this thread's CPU\n", img.cols, img.rows, what,
              frames / wall, frames / cpu);
}

}  // namespace

int main() {
  bench("grey, 1 thread", false, 1, 3000);
  bench("grey, 2 threads", false, 2, 2000);
  bench("BGR, 1 thread", true, 1, 1500);
  return 0;
}
