// The host's own messages on stderr, through the SDK's log channel
// (softservo/log.hpp): written at once, after whatever the components have
// queued, under the same level threshold (`--log-level`, `run --quiet`,
// SOFTSERVO_LOG_LEVEL) and to the same sink. Not for the control loop.
//
// Each is one line starting with its level word, as before the channel
// existed: print_error("x") writes "error: x"; a text with newlines keeps
// them (the details after an error's first line).
#pragma once

#include "softservo/log.hpp"

#include <string_view>

namespace softservo::host {

void print_error(std::string_view text);    // "error: TEXT"
void print_warning(std::string_view text);  // "warning: TEXT"
void print_note(std::string_view text);     // "note: TEXT"

// A message kept with its level word ("warning: file:line:col: ...", as the
// configuration's warnings are), written at that level; a line without a
// known word is written as a warning ("warning: LINE").
void print_line(std::string_view line);

// The threshold from the command line: --log-level LEVEL when given (and
// passed on to child processes through SOFTSERVO_LOG_LEVEL); else `quiet`
// (run --quiet) raises it to warning. Without either, SOFTSERVO_LOG_LEVEL
// or info stands; a value of it that is not a level is warned about.
void apply_log_options(std::string_view level, bool quiet);

}  // namespace softservo::host
