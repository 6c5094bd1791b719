// One case as a child process: started with its output to a file, watched
// against a wall-clock timeout, and killed (with its whole process group) if
// it overstays. A crash or a hang is an outcome, never the study's end.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include <sys/types.h>

namespace softservo::host {

struct ChildOutcome {
  int exit_code = -1;  // when it exited normally
  int signal = 0;      // when a signal ended it
  bool timed_out = false;
  double timeout_s = 0.0;
  double wall_time_s = 0.0;
  // "" for a normal exit (0, or 1 for a run that did not converge);
  // otherwise why it failed: "killed by signal 9 (SIGKILL)", "timed out
  // after 30 s", "exit code 2".
  std::string failure() const;
};

class ChildProcess {
 public:
  // Starts argv[0] with argv, stdin from /dev/null, stdout and stderr to
  // `output_file`, in its own process group. Throws Error when it cannot.
  ChildProcess(const std::vector<std::string>& argv, const std::string& output_file, double timeout_s);
  ChildProcess(ChildProcess&&) noexcept;
  ChildProcess& operator=(ChildProcess&&) noexcept;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  // Kills a child still running (the study was interrupted).
  ~ChildProcess();

  // Non-blocking: true once the child has ended (then outcome() is final).
  // Past the timeout it sends SIGTERM (a run then writes its outputs, stop
  // reason "interrupted"), and SIGKILL when that has not ended it in
  // kGrace.
  bool poll();
  const ChildOutcome& outcome() const { return outcome_; }
  // Ends the child now (SIGKILL to its process group) and reaps it.
  void kill_now();

  static constexpr std::chrono::seconds kGrace{3};

 private:
  using Clock = std::chrono::steady_clock;
  pid_t pid_ = -1;
  Clock::time_point start_, term_sent_;
  double timeout_s_ = 0.0;
  bool term_ = false;
  ChildOutcome outcome_;
};

}  // namespace softservo::host
