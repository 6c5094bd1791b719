// sim/two_way_split.hpp — runs a job as two halves on the calling thread
// and one helper thread kept for the object's life: at once (run()), or in
// the background until the caller needs the result (post(), then wait()).
//
// Why: a render (a few hundred µs, every ~8 control cycles) is split into
// two bands of rows, which halves its wall time when a second core is free;
// and a render nobody needs at once (a camera's frame that no tracker reads)
// is drawn by the helper while the caller goes on with the physics.
//
// Each half is claimed once, by whichever thread comes to it first: the
// helper takes half 1, then half 0; the caller, in wait(), takes half 0,
// then half 1. So it is never slower than doing both halves in turn: when
// the helper has not started a half (it woke late, or its core is busy with
// another process), the caller does it itself. The helper is kept off the calling thread's core (a woken thread
// is otherwise often queued behind its waker, which defeats the split).
// A helper asleep takes tens of µs to wake on a virtual machine's idle
// core; prepare() wakes it ahead of a job the caller knows is coming.
//
// Nothing here allocates (the job is a function pointer and a context), so
// it may be called in the control loop. An exception thrown by either half
// is rethrown by wait() (and so run()) after both halves have finished.
#pragma once

#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

namespace softservo::sim {

class TwoWaySplit {
 public:
  using Half = void (*)(void* context, int half);

  TwoWaySplit();
  ~TwoWaySplit();  // waits for a posted job, then stops and joins the helper
  TwoWaySplit(const TwoWaySplit&) = delete;
  TwoWaySplit& operator=(const TwoWaySplit&) = delete;

  // Calls half(context, 0) and half(context, 1), at once where it can;
  // returns when both have returned. Same as post() then wait().
  void run(Half half, void* context);
  // Hands the job to the helper and returns; the helper starts on it as
  // soon as it is awake. One job at a time: the last one must have been
  // waited for.
  void post(Half half, void* context);
  // Returns when both halves of the posted job have run (doing on this
  // thread what the helper has not started). No-op without a posted job.
  void wait();
  bool posted() const { return posted_; }

  // A job follows soon: wakes the helper now and lets it wait for the job
  // spinning, for at most kLingerMicros (then it sleeps again). Cheap when
  // the helper is already awake.
  void prepare();
  static constexpr int kLingerMicros = 2000;

  // Jobs whose half 1 ran on the helper, and those whose half 1 the caller ran.
  long helped() const { return helped_; }
  long alone() const { return alone_; }

 private:
  enum : int { kIdle, kPosted, kTaken, kDone };
  void helper_loop();
  // Claims half h for this thread (false: the other thread has it) and runs
  // it, keeping its exception.
  bool take(int h, bool on_helper);
  // Keeps the helper off the core the caller runs on now.
  void place_helper();

  std::mutex mutex_;
  std::condition_variable wake_, done_;
  bool pending_ = false, stop_ = false;         // under mutex_
  bool announced_ = false;                      // under mutex_: woken by prepare(), a job to wait for
  long announced_at_ = 0;                       // under mutex_: posts_ when prepare() was called
  std::atomic<long> posts_{0};                  // jobs posted so far
  std::atomic<int> state_[2] = {kIdle, kIdle};  // of each half
  Half job_ = nullptr;                          // written before state_ = kPosted
  void* context_ = nullptr;
  std::exception_ptr error_[2];  // of each half, by whoever ran it
  bool posted_ = false;          // caller's: a job not yet waited for
  int caller_cpu_ = -1;
  long helped_ = 0, alone_ = 0;
  std::thread helper_;  // last: started once the state above exists
};

}  // namespace softservo::sim
