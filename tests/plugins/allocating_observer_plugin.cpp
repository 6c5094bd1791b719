// Conformance must fail this observer on `no-alloc` only: on_cycle copies Δη
// into a fresh std::vector every cycle (what a naive telemetry observer that
// builds its message in the control thread does), where the contract asks
// for a preallocated buffer handed to the observer's own thread.
#include <softservo/plugin.hpp>

#include <vector>

namespace {

using namespace softservo;

class AllocatingObserver final : public Observer {
 public:
  explicit AllocatingObserver(const Context&) {}
  void on_cycle(const ObserverView& v) override {
    std::vector<double> message(v.error.data(), v.error.data() + v.error.size());  // the bug
    last_ = message.empty() ? 0.0 : message.front();
  }

 private:
  double last_ = 0.0;
};

}  // namespace

SOFTSERVO_PLUGIN(allocating_observer_plugin,
                 softservo::describe<AllocatingObserver>("broken_allocating_observer", "1.0.0",
                                                         "builds a message per cycle on the heap", {}))
