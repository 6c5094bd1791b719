// One flag per process, in the SDK library that the host and every plugin
// share, so that both sides see the same request.
#include "softservo/interrupt.hpp"

#include <atomic>

namespace softservo {

namespace {
std::atomic<bool> g_stop_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "request_stop() must be async-signal-safe");
}  // namespace

bool stop_requested() noexcept { return g_stop_requested.load(std::memory_order_relaxed); }
void request_stop() noexcept { g_stop_requested.store(true, std::memory_order_relaxed); }
void clear_stop_request() noexcept { g_stop_requested.store(false, std::memory_order_relaxed); }

}  // namespace softservo
