// Runs one check in a forked child process, so that whatever plugin code
// does — throw, abort, dereference null, hang — the kit reports it as a FAIL
// line naming the check and the exception or signal, and carries on with
// the next check.
#pragma once

#include "kit.hpp"

#include <optional>
#include <string>
#include <vector>

namespace softservo::conformance::detail {

struct IsolatedRun {
  std::vector<Result> results;     // as forwarded to the sink
  std::vector<std::string> notes;  // side-channel texts the check sent (send_note)
};

// Runs check.run in a child; each Result is forwarded to `sink` as it
// arrives. A child that throws, dies on a signal, exits early or outlives
// opt.check_timeout adds one FAIL for check.name saying so.
IsolatedRun run_isolated(const ComponentInfo& info, const Check& check, const Shape& shape, const Options& opt,
                         const Sink& sink);

// The output directory of the check being run (Context::out_dir of the
// components it makes): a fresh directory under $TMPDIR that run_isolated
// creates before the check and removes, with whatever the component wrote,
// after it. Empty outside a check.
const std::string& scratch_output_dir();

// From inside a check: passes a text to the parent (e.g. the shape the
// component constructed at). Ignored outside a child.
void send_note(const std::string& text);

}  // namespace softservo::conformance::detail
