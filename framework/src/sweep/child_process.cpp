#include "sweep/child_process.hpp"

#include "softservo/error.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <csignal>
#include <cstring>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace softservo::host {

std::string ChildOutcome::failure() const {
  if (timed_out) return fmt::format("timed out after {:g} s", timeout_s);
  if (signal != 0) {
    const char* abbrev = sigabbrev_np(signal);
    return fmt::format("killed by signal {} (SIG{})", signal, abbrev ? abbrev : "?");
  }
  if (exit_code == 0 || exit_code == 1) return {};
  return fmt::format("exit code {}", exit_code);
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const std::string& output_file, double timeout_s)
    : start_(Clock::now()), timeout_s_(timeout_s) {
  outcome_.timeout_s = timeout_s;
  if (argv.empty()) throw Error("no command to run");
  // Everything the child needs is prepared before fork(): after it, only
  // async-signal-safe calls.
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int out = ::open(output_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (out < 0) throw Error("cannot write " + output_file + ": " + std::strerror(errno));
  const int in = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  pid_ = ::fork();
  if (pid_ < 0) {
    ::close(out);
    if (in >= 0) ::close(in);
    throw Error(std::string("cannot start a case: fork: ") + std::strerror(errno));
  }
  if (pid_ == 0) {
    ::setpgid(0, 0);
    if (in >= 0) ::dup2(in, 0);
    ::dup2(out, 1);
    ::dup2(out, 2);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  ::setpgid(pid_, pid_);  // also here: no race with a kill before the child's own call
  ::close(out);
  if (in >= 0) ::close(in);
}

ChildProcess::ChildProcess(ChildProcess&& o) noexcept
    : pid_(o.pid_),
      start_(o.start_),
      term_sent_(o.term_sent_),
      timeout_s_(o.timeout_s_),
      term_(o.term_),
      outcome_(o.outcome_) {
  o.pid_ = -1;
}

ChildProcess& ChildProcess::operator=(ChildProcess&& o) noexcept {
  if (this != &o) {
    kill_now();
    pid_ = o.pid_;
    start_ = o.start_;
    term_sent_ = o.term_sent_;
    timeout_s_ = o.timeout_s_;
    term_ = o.term_;
    outcome_ = o.outcome_;
    o.pid_ = -1;
  }
  return *this;
}

ChildProcess::~ChildProcess() { kill_now(); }

bool ChildProcess::poll() {
  if (pid_ < 0) return true;
  int status = 0;
  const pid_t r = ::waitpid(pid_, &status, WNOHANG);
  const auto now = Clock::now();
  outcome_.wall_time_s = std::chrono::duration<double>(now - start_).count();
  if (r == pid_) {
    if (WIFEXITED(status)) outcome_.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) outcome_.signal = WTERMSIG(status);
    // Whatever the child left behind in its group goes with it.
    ::kill(-pid_, SIGKILL);
    pid_ = -1;
    return true;
  }
  if (r < 0 && errno != EINTR) {  // not our child any more: nothing to wait for
    outcome_.exit_code = -1;
    pid_ = -1;
    return true;
  }
  if (!term_ && outcome_.wall_time_s > timeout_s_) {
    outcome_.timed_out = true;
    term_ = true;
    term_sent_ = now;
    ::kill(-pid_, SIGTERM);
  } else if (term_ && now - term_sent_ > kGrace) {
    ::kill(-pid_, SIGKILL);
  }
  return false;
}

void ChildProcess::kill_now() {
  if (pid_ < 0) return;
  ::kill(-pid_, SIGKILL);
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
}

}  // namespace softservo::host
