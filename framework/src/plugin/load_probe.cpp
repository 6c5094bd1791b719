#include "plugin/load_probe.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace softservo::host {

namespace fs = std::filesystem;

namespace {

constexpr double kProbeTimeoutS = 10.0;
constexpr std::size_t kMaxChildOutput = 4096;

}  // namespace

std::string printable_line(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '\n') {
      if (out.empty()) continue;
      break;
    }
    out += (c >= 0x20 && c < 0x7f) ? c : '?';
    if (out.size() >= 200) break;
  }
  return out;
}

namespace {

std::string signal_name(int sig) {
  switch (sig) {
    case SIGSEGV: return "SIGSEGV";
    case SIGBUS: return "SIGBUS";
    case SIGILL: return "SIGILL";
    case SIGTRAP: return "SIGTRAP";
    case SIGABRT: return "SIGABRT";
    case SIGFPE: return "SIGFPE";
    case SIGKILL: return "SIGKILL";
    default: return "signal " + std::to_string(sig);
  }
}

// Reads the child's stderr until it closes or the deadline passes.
bool read_until(int fd, std::chrono::steady_clock::time_point deadline, std::string& out) {
  char buf[512];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(left.count()));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) return ready == 0 ? false : true;
    const ssize_t got = ::read(fd, buf, sizeof buf);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return true;  // EOF: the child is done
    if (out.size() < kMaxChildOutput) out.append(buf, static_cast<std::size_t>(got));
  }
}

struct FileStamp {
  long long size = -1, mtime_ns = -1;
};

FileStamp stamp_of(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return {};
  return {static_cast<long long>(st.st_size),
          static_cast<long long>(st.st_mtim.tv_sec) * 1'000'000'000LL + st.st_mtim.tv_nsec};
}

// One line per library: path, size, mtime, verdict, reason.
struct CacheLine {
  std::string path;
  FileStamp lib;
  bool safe = false;
  std::string reason;
};

std::vector<CacheLine> read_cache(const std::string& file) {
  std::vector<CacheLine> lines;
  std::ifstream in(file);
  std::string row;
  while (std::getline(in, row)) {
    std::istringstream cols(row);
    CacheLine l;
    std::string safe;
    if (!std::getline(cols, l.path, '\t')) continue;
    if (!(cols >> l.lib.size >> l.lib.mtime_ns >> safe)) continue;
    cols.get();
    std::getline(cols, l.reason);
    l.safe = safe == "safe";
    lines.push_back(std::move(l));
  }
  return lines;
}

// Written to a temporary file and renamed: concurrent commands never see a
// half-written cache (the last writer wins; a lost line is probed again).
void write_cache(const std::string& file, const std::vector<CacheLine>& lines) {
  std::error_code ec;
  fs::create_directories(fs::path(file).parent_path(), ec);
  const std::string tmp = file + "." + std::to_string(::getpid()) + ".tmp";
  {
    std::ofstream out(tmp);
    for (const auto& l : lines)
      out << l.path << '\t' << l.lib.size << ' ' << l.lib.mtime_ns << ' ' << (l.safe ? "safe" : "unsafe") << '\t'
          << l.reason << '\n';
    if (!out) {
      fs::remove(tmp, ec);
      return;
    }
  }
  fs::rename(tmp, file, ec);
  if (ec) fs::remove(tmp, ec);
}

}  // namespace

ProbeVerdict probe_in_child(const std::function<void()>& load, double timeout_s) {
  int pipe_fd[2];
  if (::pipe2(pipe_fd, O_CLOEXEC) != 0) return {false, std::string("cannot probe: pipe: ") + std::strerror(errno)};
  std::fflush(nullptr);  // nothing buffered is printed twice
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(pipe_fd[0]);
    ::close(pipe_fd[1]);
    return {false, std::string("cannot probe: fork: ") + std::strerror(errno)};
  }
  if (pid == 0) {
    // The child: its stderr goes to the parent, stdout nowhere; _exit so
    // that no destructor or atexit handler of the host runs twice.
    ::dup2(pipe_fd[1], STDERR_FILENO);
    const int null_fd = ::open("/dev/null", O_WRONLY);
    if (null_fd >= 0) ::dup2(null_fd, STDOUT_FILENO);
    try {
      load();
    } catch (...) {
    }
    ::_exit(0);
  }
  ::close(pipe_fd[1]);
  std::string output;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  const bool finished = read_until(pipe_fd[0], std::chrono::time_point_cast<std::chrono::steady_clock::duration>(deadline), output);
  ::close(pipe_fd[0]);
  if (!finished) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  const std::string said = printable_line(output);
  const std::string detail = said.empty() ? "" : ": " + said;
  if (!finished)
    return {false, "hung while loading (no answer within " + std::to_string(static_cast<int>(timeout_s)) + " s)"};
  if (WIFSIGNALED(status)) return {false, "crashed while loading (" + signal_name(WTERMSIG(status)) + ")" + detail};
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
    return {false, "crashed while loading (exit " + std::to_string(WEXITSTATUS(status)) + ")" + detail};
  return {true, {}};
}

std::string probe_cache_path() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return std::string(xdg) + "/softservo/plugin-probe.tsv";
  if (const char* home = std::getenv("HOME"); home && *home) return std::string(home) + "/.cache/softservo/plugin-probe.tsv";
  return {};
}

ProbeVerdict probe_library(const std::string& path, const std::function<void()>& load) {
  if (const char* mode = std::getenv("SOFTSERVO_PLUGIN_PROBE"); mode && std::string(mode) == "off") return {true, {}};
  const FileStamp lib = stamp_of(path);
  const std::string file = probe_cache_path();
  // Read once per process, not once per library: a registry asks for every
  // library of every directory in turn.
  static std::string cached_file;
  static std::vector<CacheLine> cache;
  if (cached_file != file) {
    cache = file.empty() ? std::vector<CacheLine>{} : read_cache(file);
    cached_file = file;
  }
  for (const auto& l : cache)
    if (l.path == path && l.lib.size == lib.size && l.lib.mtime_ns == lib.mtime_ns) return {l.safe, l.reason};
  const ProbeVerdict v = probe_in_child(load, kProbeTimeoutS);
  if (file.empty()) return v;
  std::erase_if(cache, [&](const CacheLine& l) { return l.path == path; });
  cache.push_back({path, lib, v.safe, v.reason});
  write_cache(file, cache);
  return v;
}

}  // namespace softservo::host
