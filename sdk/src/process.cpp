#include "softservo/process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <utility>

extern char** environ;

namespace softservo {

namespace {

using SteadyClock = std::chrono::steady_clock;

// A descriptor that closes itself.
struct Fd {
  int fd = -1;
  Fd() = default;
  explicit Fd(int f) : fd(f) {}
  Fd(Fd&& o) noexcept : fd(o.fd) { o.fd = -1; }
  Fd& operator=(Fd&& o) noexcept {
    if (this != &o) {
      reset();
      fd = o.fd;
      o.fd = -1;
    }
    return *this;
  }
  ~Fd() { reset(); }
  void reset() {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
  int release() {
    const int f = fd;
    fd = -1;
    return f;
  }
};

// Above 0, 1 and 2, so that no dup2 onto a standard stream is a no-op that
// leaves close-on-exec set (a parent started with a standard stream closed
// gets its next descriptors there).
int above_standard(int fd) {
  if (fd < 0 || fd > 2) return fd;
  const int moved = ::fcntl(fd, F_DUPFD_CLOEXEC, 3);
  ::close(fd);
  return moved;
}

struct Pipe {
  Fd read, write;
};

Pipe make_pipe() {
  int p[2];
  if (::pipe2(p, O_CLOEXEC) != 0) throw Error(std::string("cannot create a pipe: ") + std::strerror(errno));
  Pipe out{Fd(above_standard(p[0])), Fd(above_standard(p[1]))};
  if (out.read.fd < 0 || out.write.fd < 0) throw Error(std::string("cannot create a pipe: ") + std::strerror(errno));
  // The parent's end never blocks: it is drained while the child runs and
  // after it ended, whatever a grandchild still holds open.
  ::fcntl(out.read.fd, F_SETFL, ::fcntl(out.read.fd, F_GETFL) | O_NONBLOCK);
  return out;
}

Fd open_fd(const char* path, int flags, const std::string& what) {
  const int fd = above_standard(::open(path, flags | O_CLOEXEC, 0644));
  if (fd < 0) throw Error("cannot " + what + " " + path + ": " + std::strerror(errno));
  return Fd(fd);
}

int pidfd_of(pid_t pid) {
#ifdef SYS_pidfd_open
  return static_cast<int>(::syscall(SYS_pidfd_open, pid, 0));
#else
  (void)pid;
  return -1;
#endif
}

// The parent's ends and the child's ends of the standard streams, prepared
// before the child starts (after fork() only async-signal-safe calls).
struct Streams {
  Pipe out, err, result;
  Fd in_null, out_target, err_target;  // what the child's 0, 1, 2 become (-1: inherit)
  bool err_to_out = false;

  Streams(const ChildOptions& o, bool with_result) {
    if (o.null_stdin) in_null = open_fd("/dev/null", O_RDONLY, "open");
    Fd file;
    if (o.out == ChildStream::file || o.err == ChildStream::file) {
      if (o.output_file.empty()) throw Error("ChildStream::file without an output_file");
      file = open_fd(o.output_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, "write");
    }
    auto target = [&](ChildStream s, Pipe& pipe) -> Fd {
      switch (s) {
        case ChildStream::null:
          return open_fd("/dev/null", O_WRONLY, "open");
        case ChildStream::capture:
          pipe = make_pipe();
          return std::move(pipe.write);
        case ChildStream::file:
          return Fd(::fcntl(file.fd, F_DUPFD_CLOEXEC, 3));
        default:
          return Fd();
      }
    };
    out_target = target(o.out, out);
    if (o.err == ChildStream::to_stdout)
      err_to_out = true;
    else
      err_target = target(o.err, err);
    if (with_result) result = make_pipe();
  }

  // The child's side of the pipes, no longer needed by the parent.
  void close_child_ends() {
    out.write.reset();
    err.write.reset();
    result.write.reset();
    in_null.reset();
    out_target.reset();
    err_target.reset();
  }
};

// A copy of the environment with `extra` ("NAME=VALUE") set.
std::vector<std::string> merged_environment(const std::vector<std::string>& extra) {
  std::vector<std::string> env;
  for (char** e = environ; e && *e; ++e) env.emplace_back(*e);
  for (const auto& kv : extra) {
    const std::string name = kv.substr(0, kv.find('=') + 1);
    auto it = std::find_if(env.begin(), env.end(), [&](const std::string& e) { return e.rfind(name, 0) == 0; });
    if (it != env.end())
      *it = kv;
    else
      env.push_back(kv);
  }
  return env;
}

}  // namespace

std::string signal_name(int sig) {
  const char* abbrev = sigabbrev_np(sig);
  return abbrev ? std::string("SIG") + abbrev : "signal " + std::to_string(sig);
}

std::string ChildExit::describe() const {
  char buf[96];
  if (timed_out)
    std::snprintf(buf, sizeof buf, "timed out after %g s", timeout_s);
  else if (signal != 0)
    std::snprintf(buf, sizeof buf, "killed by signal %d (%s)", signal, signal_name(signal).c_str());
  else if (exit_code >= 0)
    std::snprintf(buf, sizeof buf, "exit code %d", exit_code);
  else
    std::snprintf(buf, sizeof buf, "ended with an unknown status (reaped elsewhere)");
  return buf;
}

struct ChildProcess::State {
  pid_t pid = -1;
  int pidfd = -1;
  ChildOptions opt;
  SteadyClock::time_point start;
  std::optional<SteadyClock::time_point> kill_at;  // SIGKILL then, unless it has ended
  bool killed = false, done = false;
  ChildExit exit;
  struct Reading {
    Fd fd;
    std::string data;
  } out, err, result;

  ~State() {
    if (!done && pid > 0) {
      signal_group(SIGKILL);
      int status = 0;
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
    }
    if (pidfd >= 0) ::close(pidfd);
  }

  void signal_group(int sig) const {
    if (pid > 0) ::kill(opt.own_group ? -pid : pid, sig);
  }

  // Everything the pipes hold now (they never block).
  void drain() {
    char buf[1 << 16];
    for (Reading* r : {&out, &err, &result}) {
      while (r->fd.fd >= 0) {
        const ssize_t n = ::read(r->fd.fd, buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
        if (n <= 0) {  // its end closed (or failed): done with it
          r->fd.reset();
          break;
        }
        const std::size_t keep =
            std::min(static_cast<std::size_t>(n), opt.capture_limit - std::min(opt.capture_limit, r->data.size()));
        r->data.append(buf, keep);
      }
    }
  }

  // Reaps the child when it has ended; true then.
  bool reap() {
    siginfo_t info{};
    // Seen without reaping first: while the child is a zombie its process
    // group id cannot be reused, so the group can be cleared safely.
    int rc;
    do rc = ::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT);
    while (rc < 0 && errno == EINTR);
    if (rc < 0) {  // not our child any more (reaped elsewhere): nothing to wait for
      finish(-1, 0);
      return true;
    }
    if (info.si_pid != pid) return false;
    if (opt.own_group && opt.kill_group_on_exit) ::kill(-pid, SIGKILL);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (WIFEXITED(status))
      finish(WEXITSTATUS(status), 0);
    else if (WIFSIGNALED(status))
      finish(-1, WTERMSIG(status));
    else
      finish(-1, 0);
    return true;
  }

  void finish(int code, int sig) {
    exit.exit_code = code;
    exit.signal = sig;
    exit.wall_time_s = std::chrono::duration<double>(SteadyClock::now() - start).count();
    drain();  // what the child wrote before it ended is in the pipes
    out.fd.reset();
    err.fd.reset();
    result.fd.reset();
    done = true;
    pid = -1;
  }

  // The timeout's signals, and a pending SIGKILL.
  void timers(SteadyClock::time_point now) {
    if (opt.timeout_s > 0 && !exit.timed_out && now - start >= std::chrono::duration<double>(opt.timeout_s)) {
      exit.timed_out = true;
      if (opt.grace_s > 0) {
        signal_group(SIGTERM);
        kill_at = now + std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(opt.grace_s));
      } else {
        kill_at = now;
      }
    }
    if (kill_at && !killed && now >= *kill_at) {
      signal_group(SIGKILL);
      killed = true;
    }
  }

  // The next instant a timer fires (or `limit`).
  SteadyClock::time_point next_timer(SteadyClock::time_point limit) const {
    if (opt.timeout_s > 0 && !exit.timed_out)
      limit = std::min(limit, start + std::chrono::duration_cast<SteadyClock::duration>(
                                          std::chrono::duration<double>(opt.timeout_s)));
    if (kill_at && !killed) limit = std::min(limit, *kill_at);
    return limit;
  }

  bool poll_for(double wait_s) {
    if (done) return true;
    const auto deadline = SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(
                                                   std::chrono::duration<double>(std::max(0.0, wait_s)));
    for (;;) {
      drain();
      if (reap()) return true;
      const auto now = SteadyClock::now();
      timers(now);
      if (now >= deadline) return false;
      pollfd fds[4];
      nfds_t n = 0;
      for (Reading* r : {&out, &err, &result})
        if (r->fd.fd >= 0) fds[n++] = pollfd{r->fd.fd, POLLIN, 0};
      if (pidfd >= 0) fds[n++] = pollfd{pidfd, POLLIN, 0};
      auto ms = std::chrono::ceil<std::chrono::milliseconds>(next_timer(deadline) - now).count();
      // Without a pidfd the child's end is not pollable: look again every 10 ms.
      if (pidfd < 0) ms = std::min<long long>(ms, 10);
      ::poll(fds, n, static_cast<int>(std::clamp<long long>(ms, 0, 1000)));
    }
  }
};

ChildProcess::ChildProcess(std::unique_ptr<State> s) : s_(std::move(s)) {}
ChildProcess::ChildProcess(ChildProcess&&) noexcept = default;
ChildProcess& ChildProcess::operator=(ChildProcess&&) noexcept = default;
ChildProcess::~ChildProcess() = default;

namespace {

// The program argv0 names: itself when it holds a '/', else the first
// executable file of that name on PATH. Resolved before fork(): the child
// only calls execve, which is async-signal-safe (execvp is not).
std::string resolve_program(const std::string& argv0) {
  if (argv0.find('/') != std::string::npos) return argv0;
  const char* env = std::getenv("PATH");
  const std::string path = env && *env ? env : "/usr/local/bin:/usr/bin:/bin";
  for (std::size_t from = 0;;) {
    const std::size_t colon = path.find(':', from);
    const std::string dir = path.substr(from, colon == std::string::npos ? std::string::npos : colon - from);
    std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + argv0;
    struct stat st {};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(candidate.c_str(), X_OK) == 0)
      return candidate;
    if (colon == std::string::npos) break;
    from = colon + 1;
  }
  throw SpawnError("cannot start " + argv0 + ": no such program on PATH", ENOENT);
}

// In the child, right after fork(): its group, its parent's death, its
// standard streams. Async-signal-safe calls only.
void child_setup(const Streams& io, const ChildOptions& o, pid_t parent) {
  if (o.own_group) ::setpgid(0, 0);
  if (o.die_with_parent) {
    ::prctl(PR_SET_PDEATHSIG, o.death_signal);
    if (::getppid() != parent) ::_exit(70);  // the parent died before the line above
  }
  if (io.in_null.fd >= 0) ::dup2(io.in_null.fd, 0);
  if (io.out_target.fd >= 0) ::dup2(io.out_target.fd, 1);
  if (io.err_to_out)
    ::dup2(1, 2);
  else if (io.err_target.fd >= 0)
    ::dup2(io.err_target.fd, 2);
}

}  // namespace

ChildProcess ChildProcess::spawn(const std::vector<std::string>& argv, const ChildOptions& options) {
  if (argv.empty() || argv.front().empty()) throw SpawnError("cannot start a process: no program named", EINVAL);
  const std::string program = resolve_program(argv.front());
  Streams io(options, false);
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::vector<std::string> env_text = merged_environment(options.environment);
  std::vector<char*> env;
  env.reserve(env_text.size() + 1);
  for (auto& e : env_text) env.push_back(e.data());
  env.push_back(nullptr);
  // exec's failure comes back on this pipe (closed by a successful exec).
  Pipe exec_error = make_pipe();
  ::fcntl(exec_error.read.fd, F_SETFL, ::fcntl(exec_error.read.fd, F_GETFL) & ~O_NONBLOCK);

  auto s = std::make_unique<State>();
  s->opt = options;
  s->exit.timeout_s = options.timeout_s;
  const pid_t parent = ::getpid();
  s->start = SteadyClock::now();
  const pid_t pid = ::fork();
  if (pid < 0) {
    s->done = true;
    throw SpawnError(std::string("cannot start ") + argv.front() + ": fork: " + std::strerror(errno), errno);
  }
  if (pid == 0) {
    child_setup(io, options, parent);
    // Signals as a fresh program expects them: none blocked, none ignored
    // (a host that ignores SIGPIPE must not hand that to gnuplot).
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    for (int sig = 1; sig < NSIG; ++sig)
      if (sig != SIGKILL && sig != SIGSTOP) ::sigaction(sig, &dfl, nullptr);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::execve(program.c_str(), args.data(), env.data());
    const int e = errno;
    [[maybe_unused]] const ssize_t w = ::write(exec_error.write.fd, &e, sizeof e);
    ::_exit(127);
  }
  s->pid = pid;
  if (options.own_group) ::setpgid(pid, pid);  // also here: no race with a signal before the child's own call
  exec_error.write.reset();
  io.close_child_ends();
  int exec_errno = 0;
  ssize_t got;
  do got = ::read(exec_error.read.fd, &exec_errno, sizeof exec_errno);
  while (got < 0 && errno == EINTR);
  if (got == static_cast<ssize_t>(sizeof exec_errno)) {
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    s->pid = -1;
    s->done = true;
    throw SpawnError("cannot start " + argv.front() + ": " + std::strerror(exec_errno), exec_errno);
  }
  s->pidfd = pidfd_of(pid);
  s->out.fd = std::move(io.out.read);
  s->err.fd = std::move(io.err.read);
  return ChildProcess(std::move(s));
}

ChildProcess ChildProcess::fork(const std::function<int(int result_fd)>& body, const ChildOptions& options,
                                ForkExit how) {
  Streams io(options, true);
  const pid_t parent = ::getpid();
  auto s = std::make_unique<State>();
  s->opt = options;
  s->exit.timeout_s = options.timeout_s;
  std::fflush(nullptr);  // nothing buffered is printed twice
  s->start = SteadyClock::now();
  const pid_t pid = ::fork();
  if (pid < 0) {
    s->done = true;
    throw Error(std::string("cannot fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    child_setup(io, options, parent);
    // No exec: the parent's ends would stay open here (close-on-exec never fires).
    ::close(io.out.read.fd);
    ::close(io.err.read.fd);
    ::close(io.result.read.fd);
    int code = 70;
    try {
      code = body(io.result.write.fd);
    } catch (...) {
    }
    if (how == ForkExit::normal) std::exit(code);
    ::_exit(code);
  }
  s->pid = pid;
  if (options.own_group) ::setpgid(pid, pid);  // also here: no race with a signal before the child's own call
  s->pidfd = pidfd_of(pid);
  io.close_child_ends();
  s->out.fd = std::move(io.out.read);
  s->err.fd = std::move(io.err.read);
  s->result.fd = std::move(io.result.read);
  return ChildProcess(std::move(s));
}

pid_t ChildProcess::pid() const { return s_ && !s_->done ? s_->pid : -1; }
bool ChildProcess::poll(double wait_s) { return s_->poll_for(wait_s); }

const ChildExit& ChildProcess::wait() {
  while (!s_->poll_for(1.0)) {
  }
  return s_->exit;
}

const ChildExit& ChildProcess::terminate(double grace_s) {
  if (s_->poll_for(0.0)) return s_->exit;
  s_->signal_group(SIGTERM);
  const auto now = SteadyClock::now();
  const auto at =
      now + std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(std::max(0.0, grace_s)));
  s_->kill_at = s_->kill_at ? std::min(*s_->kill_at, at) : at;
  return wait();
}

void ChildProcess::signal(int sig) {
  if (!s_->done) s_->signal_group(sig);
}

const ChildExit& ChildProcess::kill() {
  if (!s_->done) {
    s_->signal_group(SIGKILL);
    s_->killed = true;
  }
  return wait();
}

bool ChildProcess::finished() const { return s_->done; }
const ChildExit& ChildProcess::exit() const { return s_->exit; }
const std::string& ChildProcess::out() const { return s_->out.data; }
const std::string& ChildProcess::err() const { return s_->err.data; }
const std::string& ChildProcess::result() const { return s_->result.data; }
std::string ChildProcess::take_out() { return std::exchange(s_->out.data, {}); }
std::string ChildProcess::take_result() { return std::exchange(s_->result.data, {}); }

void ChildProcess::close_pipes() {
  s_->out.fd.reset();
  s_->err.fd.reset();
  s_->result.fd.reset();
}

ChildOptions capture_both() {
  ChildOptions o;
  o.out = ChildStream::capture;
  o.err = ChildStream::capture;
  return o;
}

ProcessResult run_process(const std::vector<std::string>& argv, const ChildOptions& options) {
  ChildProcess child = ChildProcess::spawn(argv, options);
  ProcessResult r;
  r.exit = child.wait();
  r.out = child.take_out();
  r.err = child.err();
  return r;
}

}  // namespace softservo
