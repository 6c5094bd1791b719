// softservo/conformance/allocation_counter.hpp — counts heap calls at the C
// allocator, to prove the `[loop]` rule "no allocation on the heap".
//
// Counting `operator new` is not enough: Eigen and OpenCV allocate through
// malloc directly. The counter therefore interposes the C allocator itself —
// malloc, calloc, realloc, free, posix_memalign, aligned_alloc, memalign and
// valloc — for the whole process that links it (the `softservo` host, which
// runs `softservo conformance`, and the tests that link
// softservo_alloc_counter). Each call is forwarded to glibc; while counting
// is on, every call on any thread is counted, or only the calls of the thread
// that started counting (CountedThreads::Calling).
//
// Which to use: the `[loop]` rule is about the call itself, so a no-alloc
// check counts the calling thread only — a driver's middleware threads (a
// ROS spinner receiving a state message, a publisher thread serialising a
// command) allocate on their own schedule, whatever the call did. A heap
// growth check ([acquire], leaks) counts every thread: a camera's own
// acquisition thread growing the heap is the camera's leak.
//
// A sanitized build (AddressSanitizer owns malloc) cannot interpose: there
// allocation_counter_works() is false and the callers skip their checks with
// a message instead of passing them.
#pragma once

#include <cstddef>

namespace softservo::conformance {

struct AllocationCount {
  long allocations = 0;     // malloc, calloc, realloc, posix_memalign, aligned_alloc, memalign, valloc
  long frees = 0;           // free of a non-null pointer
  std::size_t bytes = 0;    // bytes asked for by the counted allocations
  long long net_bytes = 0;  // usable bytes taken minus usable bytes returned (> 0: the heap grew)
  long total() const { return allocations + frees; }
};

enum class CountedThreads { All, Calling };

// Starts counting (resets the count). Not nestable.
void start_counting_allocations(CountedThreads which = CountedThreads::All);
// Stops counting and returns what was counted since the start.
AllocationCount stop_counting_allocations();

// Self-test: counts an Eigen temporary `VectorXd c = a + b`. False when the
// allocator is not interposed (sanitized build), so a zero count would prove
// nothing.
bool allocation_counter_works();

// Why allocation_counter_works() is false, for SKIP messages.
const char* allocation_counter_unavailable_reason();

// Counts the heap calls made by f().
template <class F>
AllocationCount count_allocations(F&& f, CountedThreads which = CountedThreads::All) {
  start_counting_allocations(which);
  f();
  return stop_counting_allocations();
}

}  // namespace softservo::conformance
