// A shape task through the host writes a byte-identical log.csv twice while
// other threads keep every core busy: the solver runs on the loop thread
// alone, and the camera's renders, which split each frame with a helper on
// the second core (sim/two_way_split.hpp), give the same pixels whichever
// thread draws which half and however late the helper comes.
#include "host_task_run.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

namespace {

// Threads that spin until destroyed, one per core: the loop thread and the
// render helper compete with them for the cores.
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

std::string file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("plate_edge_lift (2 s) writes the same log.csv twice with both cores busy") {
  const std::string config = std::string(SOFTSERVO_SOURCE_DIR) + "/configs/shape/plate_edge_lift.toml";
  const std::string out = std::string(SOFTSERVO_BINARY_DIR) + "/test_shape_determinism/run";
  const std::string sets = " --set task.duration=2 --quiet";
  BusyThreads load;
  simtest::run_task(config, out + "1", sets, false);
  simtest::run_task(config, out + "2", sets, false);
  const std::string a = file(out + "1/log.csv"), b = file(out + "2/log.csv");
  REQUIRE(!a.empty());
  CHECK(a == b);
}
