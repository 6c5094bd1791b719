// No heap allocation in the control cycle once running: this test binary
// links the conformance kit's allocation counter, which interposes the C
// allocator itself (malloc, calloc, realloc, free, posix_memalign,
// aligned_alloc — Eigen and OpenCV allocate there, not through operator new)
// and counts every call on every thread between two cycles of a
// steady-state linear-world run — with logging on, in virtual time and in
// wall-clock time with the acquisition thread.
#include "../faults/run_support.hpp"

#include <softservo/conformance/allocation_counter.hpp>

#include <doctest/doctest.h>

#include <Eigen/Core>

using namespace softservo;
using namespace softservo::testing;
using softservo::conformance::AllocationCount;
using softservo::conformance::start_counting_allocations;
using softservo::conformance::stop_counting_allocations;

namespace {

// Counts from the end of cycle `from` to the end of cycle `to` (an observer
// that wants no frame, so the acquisition thread stays on).
class Window final : public Observer {
 public:
  Window(long from, long to) : from_(from), to_(to) {}
  void on_cycle(const ObserverView&) override {
    ++n_;
    if (n_ == from_) {
      start_counting_allocations();
    } else if (n_ == to_) {
      const AllocationCount c = stop_counting_allocations();
      counted_ = c.total();
      done_ = true;
    }
  }
  long counted() const { return counted_; }
  bool done() const { return done_; }

 private:
  long from_, to_, n_ = 0, counted_ = -1;
  bool done_ = false;
};

}  // namespace

TEST_CASE("the counter sees allocations (so a zero below means something)") {
  // operator new and an Eigen temporary, which allocates with malloc.
  start_counting_allocations();
  auto* v = new std::vector<double>(100);
  delete v;
  const AllocationCount by_new = stop_counting_allocations();
  CHECK(by_new.allocations >= 2);
  CHECK(by_new.frees >= 2);
  static volatile int size = 32;
  const Eigen::VectorXd a = Eigen::VectorXd::Ones(size), b = Eigen::VectorXd::Ones(size);
  start_counting_allocations();
  {
    Eigen::VectorXd c = a + b;
    asm volatile("" : : "g"(c.data()) : "memory");
  }
  const AllocationCount by_eigen = stop_counting_allocations();
  CHECK(by_eigen.allocations == 1);
  CHECK(by_eigen.frees == 1);
  CHECK(softservo::conformance::allocation_counter_works());
}

TEST_CASE("virtual clock: no allocation in 1,000 steady-state cycles (logging on)") {
  auto w = std::make_shared<Window>(200, 1200);
  // A tolerance nobody reaches keeps the run going for the whole window.
  auto o = run_config("configs/linear_point_2dof.toml", "", {"task.tolerance=1e-12", "task.duration=6.0"},
                      "alloc-virtual", host::Clock::Virtual, {w});
  REQUIRE(w->done());
  MESSAGE("virtual clock: " << w->counted() << " allocations in cycles 200..1200");
  CHECK(w->counted() == 0);
}

TEST_CASE("safety limits and injected faults on the normal path do not allocate either") {
  auto w = std::make_shared<Window>(200, 700);
  auto o = run_config("configs/linear_point_2dof.toml",
                      "[[faults]]\ntype = \"hide_marker\"\nat = 1.0\ncycles = 40\n"
                      "[[faults]]\ntype = \"camera_roll\"\nat = 1.5\nvalue = 20.0\ncenter = [320.0, 240.0]\n"
                      "[[faults]]\ntype = \"drop_frames\"\nat = 2.0\ncycles = 10\n",
                      {"task.tolerance=1e-12", "task.duration=4.0", "safety.max_acceleration=500.0",
                       "safety.box_min=-1000.0", "safety.box_max=1000.0"},
                      "alloc-faults", host::Clock::Virtual, {w});
  REQUIRE(w->done());
  CHECK(w->counted() == 0);
}

TEST_CASE("wall clock with the acquisition thread: no allocation in 250 steady-state cycles, on any thread") {
  auto w = std::make_shared<Window>(100, 350);
  auto o = run_config("configs/linear_point_2dof.toml", "", {"task.tolerance=1e-12", "task.duration=1.6"}, "alloc-wall",
                      host::Clock::Wall, {w});
  REQUIRE(w->done());
  MESSAGE("wall clock: " << w->counted() << " allocations in cycles 100..350");
  CHECK(w->counted() == 0);
}
