// softservo/process.hpp — the one way softservo starts and watches a child
// process: a program (gnuplot, a study's cases, a robot server) or a
// function run in a forked copy of this process (the plugin load probe,
// conformance checks).
//
//  * No shell: the program and its arguments are an argv vector, so a path
//    with a quote, a space or a `$` is passed as it is. argv[0] is searched
//    in PATH when it holds no '/'.
//  * Its own process group (by default): a timeout or a kill reaches the
//    whole tree the child started, and what the child leaves behind in its
//    group goes when it ends. (A terminal's Ctrl-C then reaches the parent
//    only, which decides.) It dies with its parent, unless asked not to.
//  * Standard streams: inherited, /dev/null, a file, or captured through a
//    pipe that the parent drains while it waits (never a deadlock on a full
//    pipe); a capture keeps at most capture_limit bytes and drops the rest.
//  * A timeout: past it the group gets SIGTERM and, grace_s later, SIGKILL
//    (grace_s = 0: SIGKILL at once); the exit then says timed_out.
//  * How it ended: the exit code, or the signal by name ("SIGSEGV").
//
// Not for [loop] calls: starting, waiting and reading allocate and block.
#pragma once

#include "softservo/error.hpp"

#include <sys/types.h>

#include <csignal>

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace softservo {

// Where a child's standard output or error goes.
enum class ChildStream {
  inherit,    // the parent's
  null,       // /dev/null
  capture,    // a pipe the parent reads: ChildProcess::out() / err()
  file,       // ChildOptions::output_file, created or truncated (stdout and stderr share it)
  to_stdout,  // stderr only: wherever stdout goes (2>&1)
};

struct ChildOptions {
  ChildStream out = ChildStream::inherit;
  ChildStream err = ChildStream::inherit;
  bool null_stdin = true;   // stdin from /dev/null (false: the parent's)
  std::string output_file;  // for ChildStream::file
  double timeout_s = 0.0;   // wall-clock seconds from the start; 0: none
  double grace_s = 0.0;     // between the timeout's SIGTERM and SIGKILL; 0: SIGKILL at the timeout
  bool own_group = true;    // a process group of its own (see above)
  // When the child itself has ended, SIGKILL to whatever is left in its
  // group (own_group only): no stray grandchildren.
  bool kill_group_on_exit = true;
  // Sent death_signal when the parent dies, so no child outlives a host
  // that crashed or was killed (SIGTERM lets a child that has children of
  // its own end them). Linux ties this to the thread that started the
  // child: start a long-lived child from a thread that lives as long.
  bool die_with_parent = true;
  int death_signal = SIGKILL;
  std::size_t capture_limit = std::size_t{16} << 20;  // bytes kept per captured stream
  std::vector<std::string> environment;               // "NAME=VALUE", set on top of the parent's
};

// How a child ended.
struct ChildExit {
  int exit_code = -1;  // when it exited by itself (else -1)
  int signal = 0;      // the signal that ended it (else 0)
  bool timed_out = false;
  double timeout_s = 0.0;
  double wall_time_s = 0.0;  // from the start to the end
  bool success() const { return exit_code == 0 && !timed_out; }
  // "exit code 2", "killed by signal 11 (SIGSEGV)", "timed out after 10 s";
  // "exit code 0" for a success.
  std::string describe() const;
};

// "SIGSEGV", "SIGUSR1", ...; "signal 77" for one without a name.
std::string signal_name(int sig);

// A program that could not be started (not found, not executable).
class SpawnError : public Error {
 public:
  SpawnError(const std::string& message, int error_number) : Error(message), errno_(error_number) {}
  int error_number() const { return errno_; }  // ENOENT: no such program

 private:
  int errno_;
};

// How a forked child (ChildProcess::fork) leaves: at once (_exit: no
// static destructors, no flush of buffers it shares with the parent), or
// as a program does (std::exit: static destructors and atexit handlers run,
// e.g. to prove that a library's are sound).
enum class ForkExit { immediate, normal };

class ChildProcess {
 public:
  // Starts argv[0] with argv, with the parent's environment (plus
  // options.environment), every signal at its default and none blocked.
  // Throws SpawnError when the program cannot be started (not found, not
  // executable) and Error when output_file cannot be written.
  static ChildProcess spawn(const std::vector<std::string>& argv, const ChildOptions& options = {});

  // Runs `body` in a forked copy of this process; what it returns is the
  // child's exit code (an exception escaping it: 70). The body gets the
  // write end of a pipe to the parent, whose bytes arrive in result(); it
  // may close it early (then the parent knows the result is complete). The
  // child keeps the parent's signal handlers (it is a copy of the parent).
  // Throws Error when it cannot fork.
  static ChildProcess fork(const std::function<int(int result_fd)>& body, const ChildOptions& options = {},
                           ForkExit how = ForkExit::immediate);

  ChildProcess(ChildProcess&&) noexcept;
  ChildProcess& operator=(ChildProcess&&) noexcept;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  // A child still running is killed (SIGKILL to its group) and reaped. A
  // moved-from ChildProcess may only be destroyed or assigned to.
  ~ChildProcess();

  pid_t pid() const;

  // Reads what the child wrote, applies the timeout, and reaps the child
  // once it has ended. Waits up to wait_s for either. True once ended (then
  // exit() is final and every captured byte is in).
  bool poll(double wait_s = 0.0);
  // Waits until the child has ended (the timeout applies).
  const ChildExit& wait();
  // Asks it to end: SIGTERM to its group, SIGKILL when it has not ended
  // within grace_s; waits for it.
  const ChildExit& terminate(double grace_s);
  // SIGKILL to its group now; waits for it.
  const ChildExit& kill();
  // Sends `sig` to its group (to it alone without own_group); does not wait.
  void signal(int sig);

  bool finished() const;
  const ChildExit& exit() const;

  // Captured bytes so far (ChildStream::capture), and the forked body's result.
  const std::string& out() const;
  const std::string& err() const;
  const std::string& result() const;
  // Hands over (and forgets) what arrived so far: for a reader that parses
  // as the child writes.
  std::string take_out();
  std::string take_result();
  // Stops reading the child's pipes: later writes of the child fail
  // (EPIPE). For a long-lived child whose first words were all the parent
  // wanted.
  void close_pipes();

  struct State;

 private:
  explicit ChildProcess(std::unique_ptr<State> s);
  std::unique_ptr<State> s_;
};

// ChildOptions with stdout and stderr captured (and the rest as default).
ChildOptions capture_both();

// A program run to its end (spawn, then wait), by default with stdout and
// stderr captured. Throws what spawn() throws.
struct ProcessResult {
  ChildExit exit;
  std::string out, err;
};
ProcessResult run_process(const std::vector<std::string>& argv, const ChildOptions& options = capture_both());

}  // namespace softservo
