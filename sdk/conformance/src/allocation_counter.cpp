// The interposed C allocator behind allocation_counter.hpp. Linking this
// object into an executable replaces malloc & co. for the whole process
// (plugins loaded later included): each call is counted while counting is
// on, then forwarded to glibc's own implementation (__libc_*).
#include "softservo/conformance/allocation_counter.hpp"

#include <Eigen/Core>

#include <malloc.h>

#include <atomic>
#include <cerrno>

namespace softservo::conformance {

namespace {
std::atomic<bool> g_counting{false};
std::atomic<bool> g_calling_thread_only{false};
// The thread that started counting. initial-exec: the executable's own TLS,
// which no malloc call can find uninitialised.
__attribute__((tls_model("initial-exec"))) thread_local bool t_counting_thread = false;
std::atomic<long> g_allocations{0};
std::atomic<long> g_frees{0};
std::atomic<std::size_t> g_bytes{0};
std::atomic<long long> g_net_bytes{0};  // usable bytes taken minus usable bytes returned
}  // namespace

#ifndef SOFTSERVO_NO_MALLOC_INTERPOSE
}  // namespace softservo::conformance

// Called for every counted heap call: `break softservo_allocation_seen` in a
// debugger shows who allocated.
extern "C" __attribute__((noinline)) void softservo_allocation_seen() { asm volatile(""); }

namespace softservo::conformance {
namespace {
// `p` is what the allocation returned (null when it failed).
inline bool counted_here() {
  return g_counting.load(std::memory_order_relaxed) &&
         (!g_calling_thread_only.load(std::memory_order_relaxed) || t_counting_thread);
}
inline void* note_allocation(std::size_t n, void* p) {
  if (counted_here()) {
    softservo_allocation_seen();
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    g_bytes.fetch_add(n, std::memory_order_relaxed);
    if (p) g_net_bytes.fetch_add(static_cast<long long>(malloc_usable_size(p)), std::memory_order_relaxed);
  }
  return p;
}
// Before the block is returned (its size is still readable).
inline void note_free(void* p) {
  if (p && counted_here()) {
    softservo_allocation_seen();
    g_frees.fetch_add(1, std::memory_order_relaxed);
    g_net_bytes.fetch_sub(static_cast<long long>(malloc_usable_size(p)), std::memory_order_relaxed);
  }
}
}  // namespace
#endif

void start_counting_allocations(CountedThreads which) {
  t_counting_thread = true;
  g_calling_thread_only.store(which == CountedThreads::Calling);
  g_allocations.store(0);
  g_frees.store(0);
  g_bytes.store(0);
  g_net_bytes.store(0);
  g_counting.store(true);
}

AllocationCount stop_counting_allocations() {
  g_counting.store(false);
  t_counting_thread = false;
  return AllocationCount{g_allocations.load(), g_frees.load(), g_bytes.load(), g_net_bytes.load()};
}

bool allocation_counter_works() {
  // Sizes the optimiser cannot see, and data it must keep: the allocation of
  // the temporary c cannot be elided.
  static volatile int size = 16;
  Eigen::VectorXd a = Eigen::VectorXd::Ones(size), b = Eigen::VectorXd::Ones(size);
  start_counting_allocations();
  {
    Eigen::VectorXd c = a + b;
    asm volatile("" : : "g"(c.data()) : "memory");
  }
  const AllocationCount n = stop_counting_allocations();
  return n.allocations >= 1 && n.frees >= 1;
}

const char* allocation_counter_unavailable_reason() {
#ifdef SOFTSERVO_NO_MALLOC_INTERPOSE
  return "this build cannot interpose malloc (sanitized: AddressSanitizer or ThreadSanitizer owns the allocator); the "
         "normal build "
         "counts allocations";
#else
  return "the interposed malloc did not see an Eigen temporary (VectorXd c = a + b): the allocator is not "
         "interposed in this process";
#endif
}

}  // namespace softservo::conformance

#ifndef SOFTSERVO_NO_MALLOC_INTERPOSE
using softservo::conformance::note_allocation;
using softservo::conformance::note_free;

// glibc's own allocator, under the names it exports for exactly this use.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
void* __libc_memalign(std::size_t, std::size_t);
void* __libc_valloc(std::size_t);

void* malloc(std::size_t n) { return note_allocation(n, __libc_malloc(n)); }
void* calloc(std::size_t n, std::size_t size) { return note_allocation(n * size, __libc_calloc(n, size)); }
void* realloc(void* p, std::size_t n) {
  note_free(p);  // counted as the old block returned and a new one taken
  return note_allocation(n, __libc_realloc(p, n));
}
void free(void* p) {
  note_free(p);
  __libc_free(p);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) {
    note_allocation(n, nullptr);
    return EINVAL;
  }
  void* p = note_allocation(n, __libc_memalign(alignment, n));
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
void* aligned_alloc(std::size_t alignment, std::size_t n) { return note_allocation(n, __libc_memalign(alignment, n)); }
void* memalign(std::size_t alignment, std::size_t n) { return note_allocation(n, __libc_memalign(alignment, n)); }
void* valloc(std::size_t n) { return note_allocation(n, __libc_valloc(n)); }
}
#endif
