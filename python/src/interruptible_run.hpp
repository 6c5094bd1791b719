// A run that Ctrl-C stops the way SIGINT stops `softservo run`: the run goes
// on in a thread of its own with the GIL released, while the calling thread
// wakes every 50 ms to let Python see its signals. On KeyboardInterrupt the
// run is asked to stop (stop_reason "interrupted", robots at rest, outputs
// complete), waited for, and the KeyboardInterrupt raised again.
#pragma once

#include "softservo/host.hpp"

namespace softservo::python {

RunResult run_interruptibly(const Pipeline& pipeline, RunSettings settings);

}  // namespace softservo::python
