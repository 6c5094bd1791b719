// SIGINT and SIGTERM for the whole program. The handlers are installed as
// the first statement of main(): a signal during set-up (plugin scanning,
// config checks, a driver connecting) must not kill the process before a
// run can write its outputs. The handler only records
// the signal and asks the SDK's stop (softservo/interrupt.hpp), which the
// loop and a connecting driver poll.
#pragma once

#include <atomic>

namespace softservo::host {

void install_stop_signal_handlers();

// Set once SIGINT or SIGTERM has arrived (the loop's RunOptions::interrupt).
const std::atomic<bool>& stop_signal_received();

// For commands that never poll the flag (plugins, validate, report, ...):
// the default action again, so Ctrl-C ends them at once; a signal that came
// in the meantime takes effect now.
void restore_default_stop_signals();

}  // namespace softservo::host
