// softservo/interrupt.hpp — the host's "stop now" request, visible to plugins.
//
// The host sets it when the user interrupts a run (SIGINT, SIGTERM). The
// control loop checks it every cycle; a component whose set-up call can wait
// for long — a driver connecting to a robot, retrying, waiting for a
// handshake — polls it at least every 50 ms and gives up with Interrupted
// (softservo/error.hpp), so that Ctrl-C is obeyed within a fraction of a
// second even before the first cycle.
#pragma once

namespace softservo {

// True once the host has been asked to stop. [loop]: a relaxed atomic load.
bool stop_requested() noexcept;

// Sets the request. Async-signal-safe (a lock-free atomic store): the host's
// signal handler calls it.
void request_stop() noexcept;

// Clears it (a host that runs several pipelines in one process; tests).
void clear_stop_request() noexcept;

}  // namespace softservo
