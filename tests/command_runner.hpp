// Runs a command for a test, capturing its output and exit code, through
// the SDK's one child-process helper (softservo/process.hpp).
//
// run_command(TEXT) hands TEXT to /bin/sh -c, for tests that mean a shell
// (redirections, $(...), several commands); run_argv(ARGV) runs a program
// with its arguments as they are, no shell: what a path with a quote or a
// space needs.
#pragma once

#include <softservo/process.hpp>

#include <string>
#include <vector>

namespace softservo::testing {

struct CommandResult {
  int exit_code = -1;  // the exit status; 128 + N for a child ended by signal N (as a shell reports it)
  std::string output;  // stdout and stderr together, in the order written
  ChildExit exit;      // how it ended, in full (signal, timed_out)
};

// timeout_s > 0: past it, SIGTERM and (3 s later) SIGKILL to the command's
// whole process group; exit.timed_out then says so.
inline CommandResult run_argv(const std::vector<std::string>& argv, double timeout_s = 0.0) {
  ChildOptions opt;
  opt.out = ChildStream::capture;
  opt.err = ChildStream::to_stdout;
  opt.timeout_s = timeout_s;
  opt.grace_s = 3.0;
  CommandResult r;
  try {
    ProcessResult p = run_process(argv, opt);
    r.output = std::move(p.out);
    r.exit = p.exit;
    r.exit_code = p.exit.signal != 0 ? 128 + p.exit.signal : p.exit.exit_code;
  } catch (const std::exception& e) {
    r.output = e.what();
    r.exit_code = 127;  // as a shell reports a program it cannot start
  }
  return r;
}

inline CommandResult run_command(const std::string& cmd) { return run_argv({"/bin/sh", "-c", cmd}); }

}  // namespace softservo::testing
