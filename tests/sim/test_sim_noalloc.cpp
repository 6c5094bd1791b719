// The [loop] methods of the sim components do not allocate once running:
// this executable interposes malloc/calloc/realloc (every operator new, Eigen
// and OpenCV allocation goes through them) and counts calls during a loop.
#include "sim_test_util.hpp"

#include <doctest/doctest.h>

#include <atomic>
#include <cstddef>

extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

// A place for a debugger breakpoint: `break sim_alloc_seen`.
extern "C" __attribute__((noinline)) void sim_alloc_seen() { asm volatile(""); }

extern "C" void* malloc(std::size_t n) {
  if (counting.load(std::memory_order_relaxed)) {
    allocations.fetch_add(1, std::memory_order_relaxed);
    sim_alloc_seen();
  }
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t s) {
  if (counting.load(std::memory_order_relaxed)) {
    allocations.fetch_add(1, std::memory_order_relaxed);
    sim_alloc_seen();
  }
  return __libc_calloc(n, s);
}
extern "C" void* realloc(void* p, std::size_t n) {
  if (counting.load(std::memory_order_relaxed)) {
    allocations.fetch_add(1, std::memory_order_relaxed);
    sim_alloc_seen();
  }
  return __libc_realloc(p, n);
}

using namespace softservo::sim;

TEST_CASE("the counter sees allocations") {
  counting = true;
  auto* p = new std::vector<int>(100);
  counting = false;
  delete p;
  CHECK(allocations.load() >= 1);
}

TEST_CASE(
    "sim loop: arm.read/command, camera.grab, truth.track, oracle.update, world.advance and log_values do not "
    "allocate") {
  for (const bool deferred : {false, true}) {  // the frames finished by grab(), or drawn while the world steps
    CAPTURE(deferred);
    auto w = simtest::world({{"log", true}});
    SimArm arm(simtest::context(SimArm::params(), {{"log", true}}, w.get()));
    SimCamera cam(simtest::context(SimCamera::params(), {}, w.get()));
    SimTruth truth(simtest::context(SimTruth::params(), {{"extra_noise_px", 0.2}}, w.get()));
    SimOracle oracle(simtest::context(SimOracle::params(), {{"points", softservo::Ints{2}}}, w.get(), 2));
    w->start();
    cam.start();
    cam.defer_pixels(deferred);
    softservo::Frame f;
    softservo::PointSet s;
    Eigen::Vector2d x, dx = Eigen::Vector2d::Zero();
    arm.read(x);
    truth.init(nullptr, {0.0, x}, s);
    oracle.reset(x, x);
    Eigen::VectorXd wlog(static_cast<Eigen::Index>(w->log_columns().size())),
        alog(static_cast<Eigen::Index>(arm.log_columns().size()));
    bool all_ok = true;  // (no doctest assertion inside the counted loop: they may allocate)
    auto cycle = [&](int k) {
      const double t = k * 0.004;
      arm.read(x);
      all_ok = cam.grab(t, f) && all_ok;
      truth.track(&f, {t, x}, s);
      softservo::EstimatorInput in{t, 0.004, x, x, dx, dx};
      oracle.update(in);
      const Eigen::Vector2d u(0.01 * std::sin(0.5 * t), 0.012 * std::cos(0.4 * t));
      all_ok = arm.command(u, 0.004).is_ok() && w->advance(t, 0.004).is_ok() && all_ok;
      w->log_values(wlog);
      arm.log_values(alog);
      if (k % 3 == 0) cam.finish_pixels();  // a reader now and then
    };
    for (int k = 0; k < 20; ++k) cycle(k);  // warm-up: buffers reach their size
    allocations = 0;
    counting = true;
    for (int k = 20; k < 400; ++k) cycle(k);
    counting = false;
    CHECK(all_ok);
    CHECK(cam.frames_rendered() > 10);
    CHECK(allocations.load() == 0);
  }
}

TEST_CASE("a step walked by continuation (robust Newton, shifted tangents, energy line search) does not allocate") {
  auto w = simtest::world();
  w->start();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().x() = 0.001;
  w->body().set_grasp_motion(0, T);
  REQUIRE(w->body().solve().converged);  // warm-up
  T.translation().x() = 0.031;           // 30 mm in one step: too far for the fast solve
  w->body().set_grasp_motion(0, T);
  allocations = 0;
  counting = true;
  const SolveStats st = w->body().solve();
  counting = false;
  CHECK(st.converged);
  CHECK(st.substeps > 1);
  CHECK(allocations.load() == 0);
}

TEST_CASE(
    "a plate peeled off the table step by step (the contact set changes: the low-rank correction) does not allocate") {
  ElasticBody body(simtest::peeling_sheet());
  REQUIRE(body.solve().converged);  // warm-up: settled on the table
  const int touching = body.table()->contact_count(body.positions());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  allocations = 0;
  counting = true;
  bool converged = true;
  for (int k = 1; k <= 40; ++k) {  // 0.25 mm a step, as a servo cycle moves the gripper
    T.translation().z() = 0.00025 * k;
    body.set_grasp_motion(0, T);
    converged = converged && body.solve().converged;
  }
  counting = false;
  CHECK(converged);
  CHECK(body.table()->contact_count(body.positions()) < touching);
  CHECK(allocations.load() == 0);
}
