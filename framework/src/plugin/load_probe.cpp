#include "plugin/load_probe.hpp"

#include "softservo/process.hpp"
#include "softservo/version.hpp"
#include "util/checked_file.hpp"
#include "util/messages.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

namespace softservo::host {

namespace fs = std::filesystem;

namespace {

constexpr double kDefaultProbeTimeoutS = 10.0;
constexpr std::size_t kMaxChildOutput = 4096;
constexpr std::size_t kMaxFindings = 1 << 20;
// The first line of the cache file: a file in another format is ignored and
// rewritten. The number counts changes of format or of what a scan tries
// (6: a verdict that ran out of time is no longer stored, so a cache of 5
// may hold one).
constexpr const char* kCacheHeader = "# softservo plugin-probe 6";
// Each line says which host judged it: a host of another SDK (whose scan may
// judge differently) neither uses it nor drops it, so that two installed
// versions share one cache without rescanning each other's libraries.
constexpr const char* kHostStamp =
    SOFTSERVO_SDK_VERSION "/" SOFTSERVO_STR(SOFTSERVO_ABI_MAJOR) "." SOFTSERVO_STR(SOFTSERVO_API_MINOR);

// Set in the scanner child only, which exits through the host's exit path.
bool in_probe_child = false;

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

// Findings hold tabs and line breaks; a cache line may not.
std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\\')
      out += "\\\\";
    else if (c == '\n')
      out += "\\n";
    else if (c == '\t')
      out += "\\t";
    else
      out += c;
  }
  return out;
}

std::string unescape(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '\\' || i + 1 == s.size()) {
      out += s[i];
      continue;
    }
    const char c = s[++i];
    out += c == 'n' ? '\n' : c == 't' ? '\t' : c;
  }
  return out;
}

// What identifies the file a verdict was given for: not its path, size and
// mtime alone (a library swapped in with the same size and a restored
// mtime, as `cp -p` or `rsync -t` leave it, would inherit a safe verdict),
// but also the inode it is and when that inode last changed (ctime, which
// no user can set): a new file, or any write to this one, is a new stamp.
struct FileStamp {
  long long size = -1, mtime_ns = -1, ctime_ns = -1;
  unsigned long long dev = 0, ino = 0;
  bool operator==(const FileStamp&) const = default;
};

FileStamp stamp_of(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return {};
  return {static_cast<long long>(st.st_size),
          static_cast<long long>(st.st_mtim.tv_sec) * 1'000'000'000LL + st.st_mtim.tv_nsec,
          static_cast<long long>(st.st_ctim.tv_sec) * 1'000'000'000LL + st.st_ctim.tv_nsec,
          static_cast<unsigned long long>(st.st_dev), static_cast<unsigned long long>(st.st_ino)};
}

// One line per library and host: path, its stamp (size, mtime, ctime, device,
// inode), host, verdict, reason, findings.
struct CacheLine {
  std::string path;
  FileStamp lib;
  std::string host;
  bool safe = false;
  std::string reason, findings;
};

// A cache file that is not a regular file (a FIFO, /dev/zero, a link to
// /dev/full) is neither read nor replaced: reading could block or never
// end, and the user put it there. Said once.
bool usable_cache_file(const std::string& file) {
  struct stat st {};
  if (::lstat(file.c_str(), &st) != 0 || S_ISREG(st.st_mode)) return true;
  static bool said = false;
  if (!std::exchange(said, true)) print_warning("plugin probe cache " + file + " is not a regular file: not used");
  return false;
}

std::vector<CacheLine> read_cache(const std::string& file) {
  std::vector<CacheLine> lines;
  if (!usable_cache_file(file)) return lines;
  // Bounded (a cache larger than the cap is ignored and rewritten).
  std::istringstream in(try_read_regular_file(file, kMaxProbeCacheBytes, "a probe cache").text);
  std::string row;
  if (!std::getline(in, row) || row != kCacheHeader) return lines;
  while (std::getline(in, row)) {
    std::istringstream cols(row);
    CacheLine l;
    std::string safe, findings;
    if (!std::getline(cols, l.path, '\t')) continue;
    if (!(cols >> l.lib.size >> l.lib.mtime_ns >> l.lib.ctime_ns >> l.lib.dev >> l.lib.ino >> l.host >> safe)) continue;
    cols.get();
    if (!std::getline(cols, l.reason, '\t')) continue;
    std::getline(cols, findings);
    l.findings = unescape(findings);
    l.safe = safe == "safe";
    lines.push_back(std::move(l));
  }
  return lines;
}

// Written to a temporary file and renamed: concurrent commands never see a
// half-written cache (the last writer wins; a lost line is probed again).
void write_cache(const std::string& file, const std::vector<CacheLine>& lines) {
  if (!usable_cache_file(file)) return;
  std::error_code ec;
  fs::create_directories(fs::path(file).parent_path(), ec);
  const std::string tmp = file + "." + std::to_string(::getpid()) + ".tmp";
  {
    std::ofstream out(tmp);
    out << kCacheHeader << '\n';
    for (const auto& l : lines)
      out << l.path << '\t' << l.lib.size << ' ' << l.lib.mtime_ns << ' ' << l.lib.ctime_ns << ' ' << l.lib.dev << ' '
          << l.lib.ino << ' ' << l.host << ' ' << (l.safe ? "safe" : "unsafe") << '\t' << l.reason << '\t'
          << escape(l.findings) << '\n';
    if (!out) {
      fs::remove(tmp, ec);
      return;
    }
  }
  fs::rename(tmp, file, ec);
  if (ec) fs::remove(tmp, ec);
}

}  // namespace

ProbeVerdict probe_in_child(const std::function<std::string()>& scan, double timeout_s) {
  // The child: its stderr comes to the parent (for the reason of a
  // failure), stdout goes nowhere (a library may print as it loads), the
  // findings down the result pipe. Killed at the timeout (a hang).
  ChildOptions opt;
  opt.out = ChildStream::null;
  opt.err = ChildStream::capture;
  opt.timeout_s = timeout_s;
  opt.capture_limit = kMaxFindings;
  const auto body = [&scan](int result_fd) {
    std::string findings;
    try {
      findings = scan();
    } catch (...) {
    }
    for (std::size_t done = 0; done < findings.size();) {
      const ssize_t put = ::write(result_fd, findings.data() + done, findings.size() - done);
      if (put < 0 && errno == EINTR) continue;
      if (put <= 0) ::_exit(3);  // the parent is gone or the pipe broke: no exit handlers
      done += static_cast<std::size_t>(put);
    }
    // Closed before the exit: the parent then knows the findings are whole,
    // and that a crash after them came at exit.
    ::close(result_fd);
    // A library's life ends at exit, with its static destructors: a plugin
    // library is never unloaded before (its unique symbols pin it), so the
    // child exits as a host would (ForkExit::normal), and a library whose
    // destructors crash is caught here. (No leak check: the child's heap is
    // the parent's.)
    in_probe_child = true;
    return 0;
  };
  std::optional<ChildProcess> child;
  try {
    child = ChildProcess::fork(body, opt, ForkExit::normal);
  } catch (const std::exception& e) {
    return {false, std::string("cannot probe: ") + e.what(), {}, false};
  }
  const ChildExit& e = child->wait();
  const std::string said = printable_line(child->err().substr(0, kMaxChildOutput));
  const std::string detail = said.empty() ? "" : ": " + said;
  if (e.timed_out) {
    char within[32];
    std::snprintf(within, sizeof within, "%g", timeout_s);
    return {false, std::string("hung while loading (no answer within ") + within + " s)", {}, false};
  }
  // Findings arrive before the child exits: with them, the crash came at exit.
  const std::string& findings = child->result();
  const std::string when = findings.empty() ? "while loading" : "at exit";
  if (e.signal != 0) return {false, "crashed " + when + " (" + signal_name(e.signal) + ")" + detail, {}};
  if (e.exit_code != 0) return {false, "crashed " + when + " (exit " + std::to_string(e.exit_code) + ")" + detail, {}};
  return {true, {}, child->take_result()};
}

}  // namespace softservo::host

// LeakSanitizer's hook, asked at exit (sanitized builds): the scanner child
// holds the parent's whole heap, unreachable from its one thread.
extern "C" int __lsan_is_turned_off() { return softservo::host::in_probe_child ? 1 : 0; }

namespace softservo::host {

double probe_timeout_s() {
  const char* text = std::getenv("SOFTSERVO_PLUGIN_PROBE_TIMEOUT");
  if (!text || !*text) return kDefaultProbeTimeoutS;
  char* end = nullptr;
  const double s = std::strtod(text, &end);
  if (*end == '\0' && s > 0.0 && s <= 86400.0) return s;
  static bool said = false;
  if (!std::exchange(said, true))
    print_warning(std::string("SOFTSERVO_PLUGIN_PROBE_TIMEOUT='") + printable_line(text) +
                  "' is not a number of seconds in (0, 86400]: the plugin probe waits 10 s");
  return kDefaultProbeTimeoutS;
}

bool probing_enabled() {
  const char* mode = std::getenv("SOFTSERVO_PLUGIN_PROBE");
  return !(mode && std::string(mode) == "off");
}

std::string probe_cache_path() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return std::string(xdg) + "/softservo/plugin-probe.tsv";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::string(home) + "/.cache/softservo/plugin-probe.tsv";
  return {};
}

ProbeVerdict probe_library(const std::string& path, const std::function<std::string()>& scan,
                           const std::function<bool(const std::string&)>& usable) {
  const FileStamp lib = stamp_of(path);
  const std::string file = probe_cache_path();
  // Read once per process, not once per library: a registry asks for every
  // library of every directory in turn. (One lock: registries of two threads share it.)
  static std::mutex mutex;
  std::lock_guard lock(mutex);
  static std::string cached_file;
  static std::vector<CacheLine> cache;
  if (cached_file != file) {
    cache = file.empty() ? std::vector<CacheLine>{} : read_cache(file);
    cached_file = file;
  }
  for (const auto& l : cache)
    if (l.path == path && l.host == kHostStamp && l.lib == lib && lib.size >= 0 && (!l.safe || usable(l.findings)))
      return {l.safe, l.reason, l.findings};
  ProbeVerdict v = probe_in_child(scan, probe_timeout_s());
  if (file.empty() || !v.lasting) return v;
  // Read again just before writing: what other commands stored since this
  // one started is kept (the window for a lost line is one rename).
  cache = read_cache(file);
  std::erase_if(cache, [&](const CacheLine& l) { return l.path == path && l.host == kHostStamp; });
  cache.push_back({path, lib, kHostStamp, v.safe, v.reason, v.findings});
  write_cache(file, cache);
  return v;
}

}  // namespace softservo::host
