// Conformance must fail this observer on `time-budget` only: it writes its
// sample to a preallocated buffer (no heap call, no exception) but then
// sleeps 50 ms in every on_cycle, as an observer that publishes
// synchronously over a slow link would — 12 periods of a 4 ms loop.
#include <softservo/plugin.hpp>

#include <chrono>
#include <thread>

namespace {

using namespace softservo;

class SlowObserver final : public Observer {
 public:
  explicit SlowObserver(const Context&) {}
  void on_cycle(const ObserverView& view) override {
    last_t_ = view.t;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the bug
  }

 private:
  double last_t_ = 0.0;
};

}  // namespace

SOFTSERVO_PLUGIN(slow_observer_plugin, softservo::describe<SlowObserver>("broken_slow_observer", "1.0.0",
                                                                         "observer that blocks 50 ms in on_cycle", {}))
