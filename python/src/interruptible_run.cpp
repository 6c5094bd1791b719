#include "interruptible_run.hpp"

#include <softservo/interrupt.hpp>

#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <future>

namespace py = pybind11;

namespace softservo::python {

namespace {

// Waits for the run with the GIL released, 50 ms at a time; true once a
// signal handler raised (the Python error is then set).
bool wait_or_signal(std::future<RunResult>& done) {
  for (;;) {
    {
      py::gil_scoped_release nogil;
      if (done.wait_for(std::chrono::milliseconds(50)) == std::future_status::ready) return false;
    }
    if (PyErr_CheckSignals() != 0) return true;
  }
}

}  // namespace

RunResult run_interruptibly(const Pipeline& pipeline, RunSettings settings) {
  std::atomic<bool> stop{false};
  settings.stop = &stop;
  std::future<RunResult> done = std::async(std::launch::async, [&] { return pipeline.run(settings); });
  if (wait_or_signal(done)) {
    // Keep the KeyboardInterrupt, stop the run as SIGINT would, and wait
    // for its outputs before Python sees the exception.
    py::error_already_set interrupted;
    stop.store(true);
    softservo::request_stop();  // a driver still connecting polls this one
    {
      py::gil_scoped_release nogil;
      done.wait();
    }
    softservo::clear_stop_request();
    try {
      done.get();
    } catch (...) {  // the interrupt is the news; a set-up failure it caused is not
    }
    throw interrupted;
  }
  return done.get();
}

}  // namespace softservo::python
