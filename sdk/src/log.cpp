// The log channel: loggers format into a bounded queue without allocating or
// locking; the router writes the queue out to the sink, in order.
//
// The queue is D. Vyukov's bounded MPMC queue, used with many producers (any
// thread that logs) and one consumer at a time (drain(), under a mutex): a
// producer claims a slot by CAS on the enqueue position, formats into it,
// then publishes it through the slot's sequence number.
#include "softservo/log.hpp"

#include "softservo/log_router.hpp"

#include <pthread.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <mutex>
#include <new>
#include <string>

namespace softservo {

namespace {

static_assert((logging::kLogQueueRecords & (logging::kLogQueueRecords - 1)) == 0, "a power of two");

// The word a line starts with; info reads "note", as compilers print it.
const char* level_word(LogLevel level) {
  switch (level) {
    case LogLevel::Debug:
      return "debug";
    case LogLevel::Info:
      return "note";
    case LogLevel::Warning:
      return "warning";
    case LogLevel::Error:
      return "error";
  }
  return "?";
}

struct Record {
  std::atomic<std::size_t> sequence{0};
  LogLevel level = LogLevel::Info;
  std::size_t length = 0;
  char text[kLogRecordBytes + 1];  // + the newline the default sink adds
};

// Through std::cerr, as the host's messages always were: a program (or a
// test) that redirects its buffer gets them there. One write per line, so
// the lines of two processes sharing the stream do not mix.
void write_to_stderr(std::string_view line) {
  std::cerr.write(line.data(), static_cast<std::streamsize>(line.size()));
  std::cerr.flush();
}

class Router {
 public:
  Router() {
    for (std::size_t i = 0; i < slots_.size(); ++i) slots_[i].sequence.store(i, std::memory_order_relaxed);
    const char* env = std::getenv("SOFTSERVO_LOG_LEVEL");
    if (const auto level = logging::parse_level(env ? env : ""))
      threshold_.store(static_cast<int>(*level), std::memory_order_relaxed);
    ::pthread_atfork(&Router::before_fork, &Router::after_fork_in_parent, &Router::after_fork_in_child);
  }

  bool enabled(LogLevel level) const noexcept {
    return static_cast<int>(level) >= threshold_.load(std::memory_order_relaxed);
  }
  void set_threshold(LogLevel level) { threshold_.store(static_cast<int>(level), std::memory_order_relaxed); }
  LogLevel threshold() const noexcept { return static_cast<LogLevel>(threshold_.load(std::memory_order_relaxed)); }

  void push(LogLevel level, const char* prefix, const char* format, std::va_list args) noexcept {
    std::size_t pos = enqueue_.load(std::memory_order_relaxed);
    Record* slot = nullptr;
    for (;;) {
      slot = &slots_[pos & kMask];
      const std::size_t seq = slot->sequence.load(std::memory_order_acquire);
      const auto dif = static_cast<std::ptrdiff_t>(seq) - static_cast<std::ptrdiff_t>(pos);
      if (dif == 0) {
        if (enqueue_.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) break;
      } else if (dif < 0) {
        dropped_.fetch_add(1, std::memory_order_relaxed);  // full
        return;
      } else {
        pos = enqueue_.load(std::memory_order_relaxed);
      }
    }
    slot->level = level;
    slot->length = format_record(slot->text, level, prefix, format, args);
    slot->sequence.store(pos + 1, std::memory_order_release);
  }

  void drain() {
    std::lock_guard lock(mutex_);
    drain_locked();
  }

  void write_now(LogLevel level, const char* prefix, std::string_view text) {
    std::string line = std::string(level_word(level)) + ": " + prefix;
    line += text;
    std::lock_guard lock(mutex_);
    drain_locked();
    emit(level, line);
  }

  logging::Sink set_sink(logging::Sink sink) {
    std::lock_guard lock(mutex_);
    drain_locked();
    std::swap(sink_, sink);
    return sink;
  }

  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

 private:
  static constexpr std::size_t kMask = logging::kLogQueueRecords - 1;

  // "LEVEL: PREFIXMESSAGE" into text; a message too long is cut, ending "...".
  static std::size_t format_record(char* text, LogLevel level, const char* prefix, const char* format,
                                   std::va_list args) noexcept {
    int head = std::snprintf(text, kLogRecordBytes, "%s: %s", level_word(level), prefix);
    std::size_t n = head < 0 ? 0 : std::min(static_cast<std::size_t>(head), kLogRecordBytes - 1);
    const int body = std::vsnprintf(text + n, kLogRecordBytes - n, format, args);
    if (body < 0) return n;
    if (n + static_cast<std::size_t>(body) < kLogRecordBytes) return n + static_cast<std::size_t>(body);
    std::memcpy(text + kLogRecordBytes - 4, "...", 4);
    return kLogRecordBytes - 1;
  }

  void emit(LogLevel level, std::string_view line) {
    if (sink_) {
      sink_(level, line);
      return;
    }
    if (line.size() + 1 <= sizeof scratch_) {
      std::memcpy(scratch_, line.data(), line.size());
      scratch_[line.size()] = '\n';
      write_to_stderr({scratch_, line.size() + 1});
    } else {
      write_to_stderr(std::string(line) + "\n");
    }
  }

  void drain_locked() {
    for (;;) {
      Record& slot = slots_[dequeue_ & kMask];
      if (slot.sequence.load(std::memory_order_acquire) != dequeue_ + 1) break;  // empty, or being written
      emit(slot.level, {slot.text, slot.length});
      slot.sequence.store(dequeue_ + logging::kLogQueueRecords, std::memory_order_release);
      ++dequeue_;
    }
    const std::uint64_t dropped = dropped_.load(std::memory_order_relaxed);
    if (dropped != reported_dropped_) {
      const std::string line = "warning: " + std::to_string(dropped - reported_dropped_) +
                               " log messages dropped (more than " + std::to_string(logging::kLogQueueRecords) +
                               " made between two writes)";
      reported_dropped_ = dropped;
      emit(LogLevel::Warning, line);
    }
  }

  // A child forked while another thread drains must not inherit a locked
  // mutex, nor write again what the parent will write: it starts empty.
  static void before_fork();
  static void after_fork_in_parent();
  static void after_fork_in_child();

  std::atomic<int> threshold_{static_cast<int>(LogLevel::Info)};
  std::atomic<std::size_t> enqueue_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::mutex mutex_;         // held by the one consumer
  std::size_t dequeue_ = 0;  // guarded by mutex_
  std::uint64_t reported_dropped_ = 0;
  logging::Sink sink_;  // empty: stderr
  char scratch_[kLogRecordBytes + 2];
  std::array<Record, logging::kLogQueueRecords> slots_;
};

// Never destroyed: a logger may still be used by a static destructor that
// runs after this file's. Built when the SDK library is loaded (below), so
// no [loop] call is the first to build it.
Router& router() {
  alignas(Router) static unsigned char storage[sizeof(Router)];
  static Router* const r = new (storage) Router;
  return *r;
}

void Router::before_fork() { router().mutex_.lock(); }
void Router::after_fork_in_parent() { router().mutex_.unlock(); }
void Router::after_fork_in_child() {
  // The child's only thread is this one: nothing is being written into a slot.
  Router& r = router();
  for (std::size_t i = 0; i < r.slots_.size(); ++i) r.slots_[i].sequence.store(i, std::memory_order_relaxed);
  r.enqueue_.store(0, std::memory_order_relaxed);
  r.dequeue_ = 0;
  r.reported_dropped_ = r.dropped_.load(std::memory_order_relaxed);
  r.mutex_.unlock();
}

// Whatever is still queued when the process ends is written out.
struct DrainAtExit {
  DrainAtExit() { router(); }
  ~DrainAtExit() { router().drain(); }
} drain_at_exit;

std::int64_t steady_ns() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

const char* to_string(LogLevel level) {
  switch (level) {
    case LogLevel::Debug:
      return "debug";
    case LogLevel::Info:
      return "info";
    case LogLevel::Warning:
      return "warning";
    case LogLevel::Error:
      return "error";
  }
  return "?";
}

Logger::Logger(std::string_view instance, std::string_view component) noexcept {
  prefix_[0] = '\0';
  std::size_t n = 0;
  if (!instance.empty())
    n = static_cast<std::size_t>(std::max(
        0, std::snprintf(prefix_, sizeof prefix_, "[%.*s] ", static_cast<int>(instance.size()), instance.data())));
  if (!component.empty() && n < sizeof prefix_)
    std::snprintf(prefix_ + n, sizeof prefix_ - n, "(%.*s) ", static_cast<int>(component.size()), component.data());
}

bool Logger::enabled(LogLevel level) noexcept { return router().enabled(level); }

void Logger::vlog(LogLevel level, const char* format, std::va_list args) const noexcept {
  if (!enabled(level)) return;
  router().push(level, prefix_, format, args);
}

#define SOFTSERVO_LOG_AT(LEVEL) \
  std::va_list args;            \
  va_start(args, format);       \
  vlog(LEVEL, format, args);    \
  va_end(args)

void Logger::debug(const char* format, ...) const noexcept { SOFTSERVO_LOG_AT(LogLevel::Debug); }
void Logger::info(const char* format, ...) const noexcept { SOFTSERVO_LOG_AT(LogLevel::Info); }
void Logger::warning(const char* format, ...) const noexcept { SOFTSERVO_LOG_AT(LogLevel::Warning); }
void Logger::error(const char* format, ...) const noexcept { SOFTSERVO_LOG_AT(LogLevel::Error); }
void Logger::log(LogLevel level, const char* format, ...) const noexcept { SOFTSERVO_LOG_AT(level); }

#undef SOFTSERVO_LOG_AT

void Logger::write(LogLevel level, std::string_view text) const {
  if (!enabled(level)) return;
  router().write_now(level, prefix_, text);
}

bool LogThrottle::allow() noexcept {
  const std::int64_t now = steady_ns();
  if (next_ns_ != 0 && now < next_ns_) {
    ++suppressed_;
    return false;
  }
  next_ns_ = now + std::max<std::int64_t>(interval_ns_, 1);
  return true;
}

namespace logging {

void set_threshold(LogLevel level) { router().set_threshold(level); }
LogLevel threshold() noexcept { return router().threshold(); }

std::optional<LogLevel> parse_level(std::string_view text) {
  for (LogLevel level : {LogLevel::Debug, LogLevel::Info, LogLevel::Warning, LogLevel::Error})
    if (text == to_string(level)) return level;
  return std::nullopt;
}

Sink set_sink(Sink sink) { return router().set_sink(std::move(sink)); }
void drain() { router().drain(); }
std::uint64_t dropped() noexcept { return router().dropped(); }

}  // namespace logging

}  // namespace softservo
