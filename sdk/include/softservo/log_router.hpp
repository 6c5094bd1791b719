// softservo/log_router.hpp — where the messages of softservo/log.hpp go: for
// the host (and for tests, tools and other programs that load components).
// A component never needs this header.
//
// One router per process, in the SDK library. Messages of every Logger are
// queued (a bounded queue of kLogQueueRecords records, filled without
// allocation or locks) and written to the sink, in order, by drain() — which
// the host calls after each control cycle — by every Logger::write(), and at
// exit. The default sink is std::cerr (stderr); the threshold starts at
// SOFTSERVO_LOG_LEVEL (debug, info, warning or error) when that is set, else
// info. A forked child starts with an empty queue (the parent still writes
// what it had queued, once).
#pragma once

#include "softservo/log.hpp"

#include <cstdint>
#include <functional>
#include <optional>
#include <string_view>

namespace softservo::logging {

inline constexpr std::size_t kLogQueueRecords = 256;

// The lowest level written. [loop] for threshold().
void set_threshold(LogLevel level);
LogLevel threshold() noexcept;

// "debug", "info", "warning", "error" (as to_string(LogLevel) gives them).
std::optional<LogLevel> parse_level(std::string_view text);

// Receives each message as one line, level word and prefix included, without
// its newline. Called by drain() and write(), never concurrently.
using Sink = std::function<void(LogLevel level, std::string_view line)>;
// Replaces the sink (an empty one: std::cerr); returns the previous one,
// empty for std::cerr. Set-up only: not while messages are being made.
Sink set_sink(Sink sink);

// Writes every queued message to the sink, then, if some were dropped
// because the queue was full, one warning saying how many. Not [loop].
void drain();

// Messages dropped since the start because the queue was full.
std::uint64_t dropped() noexcept;

}  // namespace softservo::logging
