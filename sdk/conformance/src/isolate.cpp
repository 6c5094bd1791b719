#include "isolate.hpp"

#include <softservo/log_router.hpp>
#include <softservo/process.hpp>

#include <cxxabi.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <typeinfo>

namespace softservo::conformance::detail {

namespace {

// The child's end of the result pipe (-1 in the parent).
int g_pipe = -1;
// Where notes go when a check runs in this process (no child).
IsolatedRun* g_local = nullptr;
// The running check's output directory (scratch_output_dir()).
std::string g_scratch;

// A fresh directory for one check's outputs, removed with its contents at
// the end of the check (in the parent, after the child is gone).
class ScratchDir {
 public:
  ScratchDir() {
    std::error_code ec;
    const std::filesystem::path base = std::filesystem::temp_directory_path(ec);
    if (ec) return;  // no temporary directory: the check's outputs go to the current one
    std::string tmpl = (base / "softservo-conformance-XXXXXX").string();
    if (::mkdtemp(tmpl.data())) g_scratch = tmpl;
  }
  ~ScratchDir() {
    std::error_code ec;
    if (!g_scratch.empty()) std::filesystem::remove_all(g_scratch, ec);
    g_scratch.clear();
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
};

// Records on the pipe: a type byte (P, F, S = outcome; N = note), fields
// separated by US, the record ended by RS. Check texts never contain either.
constexpr char kField = '\x1f', kRecord = '\x1e';

void write_all(int fd, const std::string& s) {
  std::size_t done = 0;
  while (done < s.size()) {
    const ssize_t n = ::write(fd, s.data() + done, s.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
}

std::string record(char type, std::initializer_list<std::string> fields) {
  std::string out(1, type);
  for (const auto& f : fields) {
    out += kField;
    out += f;
  }
  out += kRecord;
  return out;
}

char outcome_code(Outcome o) { return o == Outcome::Pass ? 'P' : o == Outcome::Fail ? 'F' : 'S'; }

std::string demangled(const char* name) {
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> d(abi::__cxa_demangle(name, nullptr, nullptr, &status), std::free);
  return status == 0 && d ? std::string(d.get()) : std::string(name);
}

const char* const kNoThrow = "no exception escapes plugin code ([loop] calls must not throw)";

// The body of the check with exceptions turned into a FAIL of the check.
void run_guarded(const ComponentInfo& info, const Check& check, const Shape& shape, const Options& opt, Reporter& r) {
  try {
    check.run(info, shape, opt, r);
  } catch (const std::exception& e) {
    r.fail(check.name, "plugin code threw " + demangled(typeid(e).name()) + ": " + e.what(), kNoThrow);
  } catch (...) {
    r.fail(check.name, "plugin code threw an exception not derived from std::exception", kNoThrow);
  }
}

std::string signal_text(int sig) {
  const char* desc = strsignal(sig);
  return fmt::format("{} ({})", signal_name(sig), desc ? desc : "unknown");
}

}  // namespace

const std::string& scratch_output_dir() { return g_scratch; }

void send_note(const std::string& text) {
  if (g_pipe >= 0)
    write_all(g_pipe, record('N', {text}));
  else if (g_local)
    g_local->notes.push_back(text);
}

IsolatedRun run_isolated(const ComponentInfo& info, const Check& check, const Shape& shape, const Options& opt,
                         const Sink& sink) {
  IsolatedRun out;
  const ScratchDir scratch;
  const Sink forward = [&](const Result& r) {
    out.results.push_back(r);
    sink(r);
  };
  const auto run_here = [&] {
    // No child wanted or to be had: run here, still catching exceptions.
    Reporter r(info, forward);
    g_local = &out;
    run_guarded(info, check, shape, opt, r);
    g_local = nullptr;
    return out;
  };
  // SOFTSERVO_CONFORMANCE_NO_FORK=1 runs the checks in this process, for a
  // debugger (a crash then ends the run).
  const char* no_fork = std::getenv("SOFTSERVO_CONFORMANCE_NO_FORK");
  if (no_fork && *no_fork && *no_fork != '0') return run_here();
  std::cout.flush();
  std::cerr.flush();
  // The child reports on the result pipe; its stdout and stderr are the
  // kit's (a plugin that prints is seen). Killed past check_timeout.
  ChildOptions child_opt;
  child_opt.null_stdin = false;
  child_opt.timeout_s = opt.check_timeout;
  const auto body = [&](int result_fd) {
    g_pipe = result_fd;
    const Sink to_parent = [](const Result& r) {
      write_all(g_pipe, record(outcome_code(r.outcome), {r.check, r.measured, r.expected}));
    };
    Reporter r(info, to_parent);
    run_guarded(info, check, shape, opt, r);
    logging::drain();  // what the component logged: the child leaves with _exit, which runs no destructor
    return 0;          // left with _exit: no atexit handlers, no second flush of the parent's buffers
  };
  std::optional<ChildProcess> child;
  try {
    child = ChildProcess::fork(body, child_opt);
  } catch (const std::exception&) {
    return run_here();
  }
  std::string buffer;
  // Results are forwarded as they arrive: a check that hangs after its
  // first results still shows them.
  const auto take_records = [&] {
    buffer += child->take_result();
    for (std::size_t end; (end = buffer.find(kRecord)) != std::string::npos; buffer.erase(0, end + 1)) {
      const std::string rec = buffer.substr(0, end);
      std::vector<std::string> fields;
      for (std::size_t at = 1; at < rec.size() && rec[at] == kField;) {
        const std::size_t next = rec.find(kField, at + 1);
        const std::size_t stop = next == std::string::npos ? rec.size() : next;
        fields.push_back(rec.substr(at + 1, stop - at - 1));
        at = stop;
      }
      if (!rec.empty() && rec[0] == 'N' && !fields.empty())
        out.notes.push_back(fields[0]);
      else if (fields.size() == 3) {
        const Outcome o = rec[0] == 'P' ? Outcome::Pass : rec[0] == 'F' ? Outcome::Fail : Outcome::Skip;
        forward(Result{info.name, fields[0], o, fields[1], fields[2]});
      }
    }
  };
  while (!child->poll(0.2)) take_records();
  take_records();
  const ChildExit& e = child->exit();
  const std::string after =
      out.results.empty() ? std::string() : fmt::format(" (after {} results of this check)", out.results.size());
  if (e.timed_out) {
    forward(Result{
        info.name, check.name, Outcome::Fail,
        fmt::format("did not finish within {} s: plugin code hangs or is far too slow{}", opt.check_timeout, after),
        "every call returns"});
  } else if (e.signal != 0) {
    forward(Result{info.name, check.name, Outcome::Fail,
                   "plugin code crashed: killed by signal " + signal_text(e.signal) + after,
                   "plugin code neither crashes nor aborts"});
  } else if (e.exit_code != 0) {
    forward(Result{info.name, check.name, Outcome::Fail,
                   fmt::format("the process exited with status {} inside plugin code{}", e.exit_code, after),
                   "plugin code does not end the process"});
  } else if (out.results.empty()) {
    forward(Result{info.name, check.name, Outcome::Fail,
                   "the check reported nothing (plugin code ended the process with status 0?)",
                   "one result per check"});
  }
  return out;
}

}  // namespace softservo::conformance::detail
