// The slow half of a recording observer: pictures handed from the control
// thread to a writer thread of the observer's own, through a bounded ring
// of preallocated slots, so on_cycle only copies pixels (no allocation, no
// I/O) and the encoding and writing happen off the control thread.
//
// When every slot is full (the writer is behind), what push() does depends
// on the run's clock (softservo/observer.hpp):
//   * virtual time: it waits for a free slot. No deadline exists, so the
//     wait costs wall time only, and the recording of a simulated run
//     keeps every picture — it is the same file whatever the machine's load;
//   * wall-clock time: it drops the picture and counts it (dropped()):
//     waiting would make the cycle late, and a late cycle is worse for the
//     robot than a missing frame is for the recording.
//
// A sink that fails (a full disk) stops the writer: push() returns false
// from then on and error() says why; the observer reports it by throwing,
// which disables it with one warning line (the host's rule for observers).
#pragma once

#include <softservo/component.hpp>

#include <opencv2/core/mat.hpp>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace softservo::media {

// One picture in a slot of the ring.
struct Picture {
  cv::Mat image;
  std::int64_t index = -1;  // the camera frame's index (or a count without a camera)
  double t = 0.0;           // loop time, s
};

class PictureWriter {
 public:
  // Writes one picture, on the writer thread. Throws (any std::exception)
  // when it cannot; the writer then stops with that error.
  using Sink = std::function<void(const Picture&)>;

  PictureWriter(std::size_t capacity, Clock clock);
  ~PictureWriter();  // finish()
  PictureWriter(const PictureWriter&) = delete;
  PictureWriter& operator=(const PictureWriter&) = delete;

  // Starts the writer thread (on_start).
  void start(Sink sink);
  // [loop] Copies `image` into a free slot for the writer. The first push
  // (make it on_start's) sizes every slot like `image` and maps its memory;
  // later pushes of the same size and type allocate nothing. Full ring:
  // waits (virtual time) or drops (wall clock), see above. Returns false
  // once the writer has failed.
  bool push(const cv::Mat& image, std::int64_t index, double t);
  // Waits until every picture pushed is written, then stops the thread.
  void finish();

  bool failed() const { return failed_.load(std::memory_order_acquire); }
  std::string error() const;
  long pushed() const { return pushed_; }
  long dropped() const { return dropped_; }
  std::size_t capacity() const { return slots_.size(); }

 private:
  void writer_main();
  void fail(const std::string& why);
  void size_slots(const cv::Mat& like);

  std::vector<Picture> slots_;
  const bool wait_when_full_;
  Sink sink_;
  // Slot i % capacity holds picture i; [tail_, head_) are queued.
  std::atomic<std::uint64_t> head_{0}, tail_{0};
  std::atomic<bool> failed_{false}, closing_{false};
  bool sized_ = false;
  long pushed_ = 0, dropped_ = 0;
  mutable std::mutex mutex_;  // the condition variables, and error_
  std::condition_variable wake_writer_, slot_freed_;
  std::string error_;
  std::thread thread_;
};

}  // namespace softservo::media
