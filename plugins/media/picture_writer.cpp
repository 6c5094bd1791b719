#include "picture_writer.hpp"

#include <chrono>
#include <exception>

namespace softservo::media {

namespace {
// A wake-up lost between a check and a wait costs at most this long.
constexpr auto kPoll = std::chrono::milliseconds(10);
}  // namespace

PictureWriter::PictureWriter(std::size_t capacity, Clock clock)
    : slots_(capacity < 1 ? 1 : capacity), wait_when_full_(clock == Clock::Virtual) {}

PictureWriter::~PictureWriter() { finish(); }

void PictureWriter::start(Sink sink) {
  sink_ = std::move(sink);
  thread_ = std::thread([this] { writer_main(); });
}

void PictureWriter::size_slots(const cv::Mat& like) {
  // Written once here, so the pages are mapped now (the first push is
  // on_start's, which may take its time) and not by later copies in the loop.
  for (auto& slot : slots_) {
    slot.image.create(like.size(), like.type());
    slot.image.setTo(cv::Scalar::all(0));
  }
  sized_ = true;
}

bool PictureWriter::push(const cv::Mat& image, std::int64_t index, double t) {
  if (failed()) return false;
  if (!sized_) size_slots(image);
  ++pushed_;
  const std::uint64_t head = head_.load(std::memory_order_relaxed);
  if (head - tail_.load(std::memory_order_acquire) >= slots_.size()) {
    if (!wait_when_full_) {
      ++dropped_;
      return true;
    }
    std::unique_lock<std::mutex> lock(mutex_);
    while (head - tail_.load(std::memory_order_acquire) >= slots_.size() && !failed())
      slot_freed_.wait_for(lock, kPoll);
    if (failed()) return false;
  }
  Picture& slot = slots_[head % slots_.size()];
  image.copyTo(slot.image);  // same size and type as the slot: no allocation
  slot.index = index;
  slot.t = t;
  head_.store(head + 1, std::memory_order_release);
  wake_writer_.notify_one();
  return true;
}

void PictureWriter::writer_main() {
  for (;;) {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) {
      if (closing_.load(std::memory_order_acquire)) return;
      std::unique_lock<std::mutex> lock(mutex_);
      wake_writer_.wait_for(lock, kPoll, [&] {
        return tail != head_.load(std::memory_order_acquire) || closing_.load(std::memory_order_acquire);
      });
      continue;
    }
    try {
      sink_(slots_[tail % slots_.size()]);
    } catch (const std::exception& e) {
      return fail(e.what());
    } catch (...) {
      return fail("the writer threw a non-standard exception");
    }
    tail_.store(tail + 1, std::memory_order_release);
    slot_freed_.notify_one();
  }
}

void PictureWriter::fail(const std::string& why) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // OpenCV's own messages span lines: the first says it.
    error_ = why.substr(0, why.find('\n'));
  }
  failed_.store(true, std::memory_order_release);
  slot_freed_.notify_all();
}

void PictureWriter::finish() {
  if (!thread_.joinable()) return;
  closing_.store(true, std::memory_order_release);
  wake_writer_.notify_one();
  thread_.join();
}

std::string PictureWriter::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

}  // namespace softservo::media
