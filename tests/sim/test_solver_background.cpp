// Background refactorisation (solver.refactor = "background",
// sim/solver.hpp): the factorisations run on a helper thread and are handed
// over at steps fixed by the step count, so
//  - the same steps give the same bits, also while other threads keep both
//    cores busy (the helper then comes late and the loop thread computes the
//    factorisation itself at the hand-over: same input, same result);
//  - the equilibria are the inline solver's within the solves' tolerance;
//  - a whole task through the host writes a byte-identical log.csv twice,
//    under the same load.
#include "host_task_run.hpp"
#include "sim_test_util.hpp"

#include "sim/body.hpp"

#include <doctest/doctest.h>

#include <atomic>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using namespace sim;

namespace {

// Threads that spin until destroyed: one per core, so the helper thread
// competes for a core with them and is often late.
class BusyThreads {
 public:
  BusyThreads() {
    const unsigned n = std::max(2u, std::thread::hardware_concurrency());
    for (unsigned i = 0; i < n; ++i)
      threads_.emplace_back([this] {
        volatile double x = 1.0;
        while (!stop_.load(std::memory_order_relaxed)) x = x * 1.0000001 + 1e-9;
      });
  }
  ~BusyThreads() {
    stop_ = true;
    for (auto& t : threads_) t.join();
  }
  BusyThreads(const BusyThreads&) = delete;
  BusyThreads& operator=(const BusyThreads&) = delete;

 private:
  std::atomic<bool> stop_{false};
  std::vector<std::thread> threads_;
};

BodyConfig sheet(Refactor refactor, double tolerance = 1e-6) {
  BodyConfig c = simtest::peeling_sheet();
  c.solver.tolerance = tolerance;
  c.solver.refactor = refactor;
  c.solver.handover_steps = 3;
  return c;
}

// The sheet's grasp lifted 20 mm and moved 8 mm sideways in 80 steps, then
// back in 40: every step's node positions, one after the other.
std::vector<double> peel(Refactor refactor, long* handovers = nullptr, double tolerance = 1e-6) {
  ElasticBody body(sheet(refactor, tolerance));
  std::vector<double> out;
  REQUIRE(body.solve().converged);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int k = 1; k <= 120; ++k) {
    const int s = k <= 80 ? k : 160 - 2 * k;
    T.translation() = Eigen::Vector3d(0.0001 * s, 0.0, 0.00025 * s);
    body.set_grasp_motion(0, T);
    REQUIRE(body.solve().converged);
    out.insert(out.end(), body.positions().data(), body.positions().data() + body.positions().size());
  }
  if (handovers) *handovers = body.solver().handovers();
  return out;
}

std::string file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("background refactorisation: the same bits with the cores idle and busy") {
  long handovers = 0;
  const std::vector<double> idle = peel(Refactor::Background, &handovers);
  std::vector<double> busy;
  {
    BusyThreads load;
    busy = peel(Refactor::Background);
  }
  MESSAGE(handovers << " factorisations handed over from the background");
  CHECK(handovers > 0);  // the route under test was taken
  REQUIRE(idle.size() == busy.size());
  CHECK(idle == busy);
}

TEST_CASE("background refactorisation: the inline solver's equilibria within the tolerance") {
  // A sheet on a table is soft in bending: at the default tolerance two
  // solvers that both stop at max |r| <= 1e-6 E h² may differ by microns, as
  // the inline solver does from plain Newton (printed). At 1e-9 E h² both
  // are at the same equilibrium within 1e-8 m (as in test_contact_update).
  auto worst = [](const std::vector<double>& a, const std::vector<double>& b) {
    REQUIRE(a.size() == b.size());
    double w = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) w = std::max(w, std::abs(a[i] - b[i]));
    return w;
  };
  const double tight = worst(peel(Refactor::Inline, nullptr, 1e-9), peel(Refactor::Background, nullptr, 1e-9));
  const double loose = worst(peel(Refactor::Inline), peel(Refactor::Background));
  MESSAGE("largest difference of a node position, inline vs background: " << tight << " m at tolerance 1e-9, " << loose
                                                                          << " m at 1e-6");
  CHECK(tight < 1e-8);
}

TEST_CASE("background refactorisation: a whole task writes the same log.csv twice under load") {
  const std::string config = std::string(SOFTSERVO_SOURCE_DIR) + "/configs/shape/plate_edge_lift.toml";
  const std::string out = std::string(SOFTSERVO_BINARY_DIR) + "/test_solver_background/run";
  const std::string sets = " --set world.solver.refactor=background --set task.duration=4 --quiet";
  BusyThreads load;
  simtest::run_task(config, out + "1", sets, false);
  simtest::run_task(config, out + "2", sets, false);
  const std::string a = file(out + "1/log.csv"), b = file(out + "2/log.csv");
  REQUIRE(!a.empty());
  CHECK(a == b);
}
