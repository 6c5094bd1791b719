// One helper thread that runs the second half of each job, or leaves it to
// the caller when it comes too late.
#include "sim/two_way_split.hpp"

#include <pthread.h>
#include <sched.h>

#include <chrono>
#include <utility>

namespace sim {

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
    int expected = kPosted;
    if (!state_.compare_exchange_strong(expected, kTaken, std::memory_order_acq_rel)) continue;  // the caller took it
    try {
      job_(context_, 1);
    } catch (...) {
      error_ = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      state_.store(kDone, std::memory_order_release);
      pending_ = false;  // set by the run() of this job, which it has served
    }
    done_.notify_one();
  }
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
  place_helper();
  job_ = half;
  context_ = context;
  state_.store(kPosted, std::memory_order_release);
  posts_.fetch_add(1, std::memory_order_release);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_ = true;
  }
  wake_.notify_one();
  std::exception_ptr mine;
  try {
    half(context, 0);
  } catch (...) {
    mine = std::current_exception();
  }
  int expected = kPosted;
  if (state_.compare_exchange_strong(expected, kTaken, std::memory_order_acq_rel)) {  // the helper is late: do it here
    ++alone_;
    try {
      half(context, 1);
    } catch (...) {
      if (!mine) mine = std::current_exception();
    }
  } else {  // the helper has it: wait for it to finish
    ++helped_;
    for (int i = 0; i < kSpins && state_.load(std::memory_order_acquire) != kDone; ++i) pause();
    if (state_.load(std::memory_order_acquire) != kDone) {
      std::unique_lock<std::mutex> lock(mutex_);
      done_.wait(lock, [this] { return state_.load(std::memory_order_acquire) == kDone; });
    }
    if (error_ && !mine) mine = error_;
    error_ = nullptr;
  }
  state_.store(kIdle, std::memory_order_relaxed);
  if (mine) std::rethrow_exception(mine);
}

}  // namespace sim
