// softservo/log.hpp — the logging channel of components and of the host
// (API minor 7).
//
// Every component gets a Logger in its Context (`ctx.log`), named after its
// place in the pipeline and its component name; a message is one line on
// the host's stderr, led by its level and that name:
//
//   warning: [features[1]] (angle) points 0 and 1 coincide; η held at 0
//
//   class MyTracker final : public softservo::Tracker {
//     explicit MyTracker(const Context& ctx) : log_(ctx.log) {}
//     bool track(...) override {                       // [loop]
//       if (lost && lost_report_.allow())
//         log_.warning("point %d lost at t = %.3f s", i, ctx.t);
//       ...
//     }
//     softservo::Logger log_;
//     softservo::LogThrottle lost_report_{1.0};       // at most once a second
//   };
//
// Levels, lowest first: debug, info, warning, error. The host writes a
// message whose level is at or above its threshold (info unless told
// otherwise: `softservo --log-level LEVEL`, `run --quiet` = warning, or the
// environment variable SOFTSERVO_LOG_LEVEL) and drops the rest for the cost
// of one atomic load. Each line starts with the level: `debug: `, `note: `
// (info, as compilers print it), `warning: `, `error: `.
//
// Loop safety: debug(), info(), warning(), error() and log() are [loop]
// calls — from any thread, in any call of a component. They never allocate,
// throw or block: the message is formatted (printf-style, checked by the
// compiler; no positional `%1$` arguments) into a fixed-size record,
// prefix included and cut to kLogRecordBytes, and put on a bounded queue
// that the host writes out after the cycle (and before any message of its
// own, and at exit), in the order the messages were made. When the queue is
// full a message is dropped and counted; the host reports the count. A
// message made every cycle still fills the queue: rate-limit it with a
// LogThrottle.
//
// write() is the one call that is not loop-safe: it writes a text of any
// length at once (after the queued messages), for set-up code — a
// constructor, a start-like call — and for the host's own messages.
#pragma once

#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <string_view>

#if defined(__GNUC__)
#define SOFTSERVO_PRINTF_FORMAT(format_index, first_arg) __attribute__((format(printf, format_index, first_arg)))
#else
#define SOFTSERVO_PRINTF_FORMAT(format_index, first_arg)
#endif

namespace softservo {

enum class LogLevel : std::uint8_t { Debug, Info, Warning, Error };

// "debug", "info", "warning", "error": the names --log-level takes.
const char* to_string(LogLevel level);

// A queued message holds at most this many bytes: level word, prefix and text.
inline constexpr std::size_t kLogRecordBytes = 512;
// A logger's prefix ("[features[1]] (angle) ") is cut to this many bytes.
inline constexpr std::size_t kLogPrefixBytes = 96;

class Logger {
 public:
  // No prefix: the host's own channel.
  Logger() noexcept { prefix_[0] = '\0'; }
  // "[INSTANCE] (COMPONENT) ", e.g. Logger("features[1]", "angle"); an
  // empty part is left out.
  Logger(std::string_view instance, std::string_view component) noexcept;

  const char* prefix() const noexcept { return prefix_; }

  // [loop] Whether a message of `level` would be written (the host's
  // threshold); check it before preparing an expensive argument.
  static bool enabled(LogLevel level) noexcept;

  // [loop] A printf-style message; see the header's comment.
  void debug(const char* format, ...) const noexcept SOFTSERVO_PRINTF_FORMAT(2, 3);
  void info(const char* format, ...) const noexcept SOFTSERVO_PRINTF_FORMAT(2, 3);
  void warning(const char* format, ...) const noexcept SOFTSERVO_PRINTF_FORMAT(2, 3);
  void error(const char* format, ...) const noexcept SOFTSERVO_PRINTF_FORMAT(2, 3);
  void log(LogLevel level, const char* format, ...) const noexcept SOFTSERVO_PRINTF_FORMAT(3, 4);
  void vlog(LogLevel level, const char* format, std::va_list args) const noexcept;

  // Not [loop]: writes `text` (any length, newlines kept) at once, after
  // every queued message. For set-up code and the host's own messages.
  void write(LogLevel level, std::string_view text) const;

 private:
  char prefix_[kLogPrefixBytes];
};

// Lets a repeated message through at most once per `interval_s` seconds of
// the steady clock (after ros2_control's RCLCPP_WARN_THROTTLE), and counts
// what it held back. One per message site; not shared between threads.
//
//   if (throttle.allow()) log_.warning("... (%llu more since)", throttle.take_suppressed());
class LogThrottle {
 public:
  explicit LogThrottle(double interval_s) noexcept : interval_ns_(static_cast<std::int64_t>(interval_s * 1e9)) {}
  // [loop] True for the first call and then once per interval.
  bool allow() noexcept;
  // [loop] How many calls allow() refused since the last take_suppressed().
  unsigned long long take_suppressed() noexcept {
    const unsigned long long n = suppressed_;
    suppressed_ = 0;
    return n;
  }

 private:
  std::int64_t interval_ns_;
  std::int64_t next_ns_ = 0;  // steady-clock time of the next message let through; 0 = none yet
  unsigned long long suppressed_ = 0;
};

}  // namespace softservo
