// A single-producer single-consumer triple buffer: the producer always has a
// slot to write, the consumer always gets the newest complete value, and
// neither ever waits for the other (lock-free, no allocation after
// construction). Values the consumer has not taken are overwritten — right
// for measurements, where only the newest one matters.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

namespace softservo::host::rt {

template <class T>
class TripleBuffer {
 public:
  // `init` sizes every slot (e.g. a PointSet with k points), so that later
  // copies of same-sized values never allocate.
  explicit TripleBuffer(const T& init) : slots_{init, init, init} {}

  // Producer: the slot to fill, then publish().
  T& write_slot() { return slots_[write_]; }
  void publish() {
    const std::uint8_t old = shared_.exchange(static_cast<std::uint8_t>(write_ | kFresh), std::memory_order_acq_rel);
    write_ = old & kIndex;
  }

  // Consumer: makes the newest published value current if there is one;
  // returns whether it was new. read() is the current value.
  bool update() {
    if (!(shared_.load(std::memory_order_relaxed) & kFresh)) return false;
    const std::uint8_t old = shared_.exchange(read_, std::memory_order_acq_rel);
    read_ = old & kIndex;
    return true;
  }
  const T& read() const { return slots_[read_]; }

 private:
  static constexpr std::uint8_t kIndex = 0x3, kFresh = 0x4;
  std::array<T, 3> slots_;
  std::uint8_t write_ = 0, read_ = 1;
  std::atomic<std::uint8_t> shared_{2};
};

}  // namespace softservo::host::rt
