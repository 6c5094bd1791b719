// One helper thread that runs the halves of each job it comes to before the
// caller does.
#include "sim/two_way_split.hpp"

#include <pthread.h>
#include <sched.h>

#include <chrono>
#include <utility>

namespace softservo::sim {

namespace {
// Spins this long for the helper's half before sleeping on the condition:
// the halves are about equal, so the wait is usually short.
constexpr int kSpins = 20000;
inline void pause() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}
}  // namespace

TwoWaySplit::TwoWaySplit() : helper_([this] { helper_loop(); }) {}

TwoWaySplit::~TwoWaySplit() {
  try {
    wait();  // a job posted and never waited for
  } catch (...) {
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  helper_.join();
}

void TwoWaySplit::helper_loop() {
  for (;;) {
    bool announced = false;
    long announced_at = 0;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return pending_ || stop_; });
      if (stop_) return;
      pending_ = false;
      announced = std::exchange(announced_, false);
      announced_at = announced_at_;
    }
    // Announced: wait for the next job to be posted, spinning (and looking at
    // the clock now and then). Once one has been posted, stop waiting: it is
    // ours, or the caller has already taken it.
    if (announced) {
      const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(kLingerMicros);
      for (int i = 1; posts_.load(std::memory_order_acquire) == announced_at; ++i) {
        pause();
        if (i % 64 == 0 && std::chrono::steady_clock::now() > until) break;
      }
    }
    take(1, true);
    take(0, true);
  }
}

bool TwoWaySplit::take(int h, bool on_helper) {
  int expected = kPosted;
  if (!state_[h].compare_exchange_strong(expected, kTaken, std::memory_order_acq_rel)) return false;
  try {
    job_(context_, h);
  } catch (...) {
    error_[h] = std::current_exception();
  }
  if (!on_helper) {
    state_[h].store(kDone, std::memory_order_release);
    return true;
  }
  {
    // Under the lock, with the wake-up flag: a caller that sees this half
    // done and posts the next job sets the flag after this, never before.
    std::lock_guard<std::mutex> lock(mutex_);
    state_[h].store(kDone, std::memory_order_release);
    pending_ = false;
  }
  done_.notify_one();
  return true;
}

void TwoWaySplit::place_helper() {
  const int cpu = sched_getcpu();
  if (cpu < 0 || cpu == caller_cpu_) return;
  caller_cpu_ = cpu;
  cpu_set_t allowed;
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) return;
  if (CPU_COUNT(&allowed) < 2 || !CPU_ISSET(cpu, &allowed)) return;
  CPU_CLR(cpu, &allowed);
  pthread_setaffinity_np(helper_.native_handle(), sizeof allowed, &allowed);
}

void TwoWaySplit::prepare() {
  place_helper();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_ = true;
    announced_ = true;
    announced_at_ = posts_.load(std::memory_order_relaxed);
  }
  wake_.notify_one();
}

void TwoWaySplit::run(Half half, void* context) {
  post(half, context);
  wait();
}

void TwoWaySplit::post(Half half, void* context) {
  place_helper();
  job_ = half;
  context_ = context;
  error_[0] = error_[1] = nullptr;
  state_[0].store(kPosted, std::memory_order_release);
  state_[1].store(kPosted, std::memory_order_release);
  posted_ = true;
  posts_.fetch_add(1, std::memory_order_release);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_ = true;
  }
  wake_.notify_one();
}

void TwoWaySplit::wait() {
  if (!posted_) return;
  posted_ = false;
  take(0, false);
  if (take(1, false))
    ++alone_;  // the helper is late: done here
  else
    ++helped_;
  for (auto& state : state_) {
    for (int i = 0; i < kSpins && state.load(std::memory_order_acquire) != kDone; ++i) pause();
    if (state.load(std::memory_order_acquire) != kDone) {
      std::unique_lock<std::mutex> lock(mutex_);
      done_.wait(lock, [&state] { return state.load(std::memory_order_acquire) == kDone; });
    }
  }
  state_[0].store(kIdle, std::memory_order_relaxed);
  state_[1].store(kIdle, std::memory_order_relaxed);
  for (auto& error : error_)
    if (error) std::rethrow_exception(std::exchange(error, nullptr));
}

}  // namespace softservo::sim
