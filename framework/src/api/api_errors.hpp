// The library's errors at its boundary: the host's located configuration
// errors become softservo::PipelineError (file, line, column, message); the
// rest pass as they are (PluginError, Error).
#pragma once

#include "config/source_location.hpp"
#include "softservo/host.hpp"

namespace softservo::host {

template <class F>
auto translating_errors(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const LocatedError& e) {
    throw PipelineError(e.where().file, e.where().line, e.where().column, e.bare_message());
  }
}

}  // namespace softservo::host
