// sim/two_way_split.hpp — runs a job as two halves at once: half 0 on the
// calling thread, half 1 on one helper thread kept for the object's life.
//
// Why: a render (a few hundred µs, every ~8 control cycles) is split into
// two bands of rows, which halves its wall time when a second core is free.
//
// Never slower than doing both halves in turn: when the calling thread has
// finished half 0 and the helper has not yet started half 1 (it woke late,
// or its core is busy with another process), the calling thread takes half
// 1 itself. The helper is kept off the calling thread's core (a woken thread
// is otherwise often queued behind its waker, which defeats the split).
// A helper asleep takes tens of µs to wake on a virtual machine's idle
// core; prepare() wakes it ahead of a job the caller knows is coming.
//
// run() does not allocate (the job is a function pointer and a context), so
// it may be called in the control loop. An exception thrown by either half
// is rethrown by run() after both halves have finished.
#pragma once

#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

namespace sim {

class TwoWaySplit {
 public:
  using Half = void (*)(void* context, int half);

  TwoWaySplit();
  ~TwoWaySplit();  // stops and joins the helper
  TwoWaySplit(const TwoWaySplit&) = delete;
  TwoWaySplit& operator=(const TwoWaySplit&) = delete;

  // Calls half(context, 0) and half(context, 1), at once where it can;
  // returns when both have returned. One job at a time (not reentrant).
  void run(Half half, void* context);

  // A job follows soon: wakes the helper now and lets it wait for the job
  // spinning, for at most kLingerMicros (then it sleeps again). Cheap when
  // the helper is already awake.
  void prepare();
  static constexpr int kLingerMicros = 2000;

  // Jobs whose half 1 ran on the helper, and those the caller ran itself.
  long helped() const { return helped_; }
  long alone() const { return alone_; }

 private:
  enum : int { kIdle, kPosted, kTaken, kDone };
  void helper_loop();
  // Keeps the helper off the core the caller runs on now.
  void place_helper();

  std::mutex mutex_;
  std::condition_variable wake_, done_;
  bool pending_ = false, stop_ = false;  // under mutex_
  bool announced_ = false;               // under mutex_: woken by prepare(), a job to wait for
  long announced_at_ = 0;                // under mutex_: posts_ when prepare() was called
  std::atomic<long> posts_{0};           // jobs posted so far
  std::atomic<int> state_{kIdle};        // of half 1
  Half job_ = nullptr;                   // written before state_ = kPosted
  void* context_ = nullptr;
  std::exception_ptr error_;             // of half 1 on the helper
  int caller_cpu_ = -1;
  long helped_ = 0, alone_ = 0;
  std::thread helper_;  // last: started once the state above exists
};

}  // namespace sim
