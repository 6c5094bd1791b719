// softservo/conformance/conformance.hpp — the conformance kit: black-box
// checks that a component honours the contract of its kind (the interface
// headers in softservo/*.hpp), run by `softservo conformance LIB_OR_NAME`.
//
// Every check yields one Result: PASS, FAIL or SKIP, what was measured and
// what was expected, so a failing line says how far off the component is.
// A SKIP always carries its reason ("needs a [world]", "device absent",
// "not applicable: ..."); it is never a silent pass.
//
// Every check runs in a forked child process: an exception, abort, crash or
// hang in plugin code becomes a FAIL line naming the check and the exception
// or signal, and the remaining checks still run.
//
// The kit knows nothing of how a component was loaded: it is handed the
// ComponentInfo a library exported (and the library's ABI descriptor) and
// drives the component only through its public interface.
//
// Traits the kit reads (ComponentInfo::traits):
//   "needs-world"  made only inside a pipeline with a [world]: only the
//                  metadata checks run, the rest are skipped;
//   "passive"      (controller) H never increases on an exact-Â plant;
//   "model-based"  (controller) ignores Â and uses its own object model, so
//                  the checks that assume an arbitrary plant are skipped;
//   "static"       (estimator) keeps the Â it was configured with, so
//                  "converges to A" becomes "Â stays as configured";
//   "needs-peer"   its input comes from another process (e.g. ros.points: a
//                  topic), not from anything the kit can feed it: construct
//                  and leaks run, the kind's checks are skipped — except for
//                  a robot given a peer (Options::peer), which gets them all;
//   "follow-tolerance=F"  (robot) the relative error by which x may miss the
//                  integral of accepted commands (check `follows`; default 0.2);
//   "reads-x"      (tracker) computes s from x, not from images, so the
//                  image checks do not apply.
#pragma once

#include "softservo/component.hpp"
#include "softservo/version.hpp"

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace softservo::conformance {

// Untested: every check of the component's kind was skipped (or it could
// not be built), so nothing of its contract was seen; the CLI exits nonzero.
enum class Outcome { Pass, Fail, Skip, Untested };
const char* to_string(Outcome o);

struct Result {
  std::string component;  // component name, or the library for library checks
  std::string check;      // short id, e.g. "jacobian", "velocity-limit"
  Outcome outcome = Outcome::Pass;
  std::string measured;  // what the kit observed
  std::string expected;  // what the contract asks (for SKIP: why skipped)
};

// "PASS  point  jacobian  max |J − J_fd| = 2e-10 (expected ≤ 1e-6)".
std::string format(const Result& r);

// Receives results as they are produced (the CLI prints them at once, so a
// slow check shows progress).
using Sink = std::function<void(const Result&)>;

struct Options {
  std::uint64_t seed = 1;  // every random draw of the kit derives from it
  // Parameter values given by the author (`conformance --set K=V`), already
  // checked against the declaration. A component that declares K is checked
  // with these values only, instead of the parameter sets the kit draws
  // from the declarations.
  std::map<std::string, Value> overrides;
  // Features: check only at this many points (`--points N`); 0 = the kit's
  // choice (the smallest n accepted, the smallest + 1, 5 and 8).
  int points = 0;
  // Seconds a single check may run before it is stopped and failed.
  int check_timeout = 300;
  // Robots: the author's peer — a fake robot or the bridge to a real one —
  // as an argv (`conformance --peer "CMD ..."`). Each robot check starts it
  // afresh in a new directory, waits for its first line on stdout (its
  // "ready"), then builds the driver with Context::base_dir = that
  // directory; `{dir}` in an argument is replaced by it (also in the
  // peer's environment as SOFTSERVO_PEER_DIR). The checks kill (SIGKILL)
  // and stop (SIGSTOP) its process group to play a peer that dies or hangs.
  // Empty: no peer; the checks that need one are skipped.
  std::vector<std::string> peer;
  double peer_ready_timeout = 10.0;  // s to wait for the peer's first line
};

// One check of the kit, for `softservo conformance --list`.
struct CheckDescription {
  std::string kinds;   // "all", or the kind it applies to, e.g. "feature"
  std::string name;    // the id in result lines
  std::string proves;  // one line: what passing it proves
};
std::vector<CheckDescription> list_checks();

// Checks the library-level descriptor: every field filled, versions equal
// to the SDK the kit was built with. `library` names the file in messages.
void check_descriptor(const PluginDescriptor& d, const std::string& library, const Sink& sink);

// Runs the common checks and the checks of info.kind on one component.
void check_component(const ComponentInfo& info, const Options& opt, const Sink& sink);

// A peer command line as `--peer` takes it ("softservo-robot-server --socket
// '{dir}/robot.sock'") → its words: split at blanks; single and double
// quotes group; a backslash escapes one character. No shell runs it. Throws
// Error on an unclosed quote.
std::vector<std::string> split_command(const std::string& text);

// Counts outcomes (for the summary line and the exit code).
struct Tally {
  int pass = 0, fail = 0, skip = 0, untested = 0;
  void add(const Result& r);
};

}  // namespace softservo::conformance
