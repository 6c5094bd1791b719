// Proves a plugin library safe to load before the host loads it, as
// GStreamer's plugin scanner does: the library is first loaded in a child
// process. A library whose loading crashes (SIGSEGV, SIGTRAP, an ld.so
// assertion), aborts or hangs is then reported by name and reason — "crashed
// while loading (SIGSEGV)" — and never takes the host down; `softservo
// plugins`, `validate` and `run` go on with the others.
//
// The child also reports what it found in the library (its findings: the
// component index of plugin/library_index.hpp), so the host need not load a
// library to know what it holds. Verdicts and findings are cached by the
// library's path and its file's identity (device, inode, size, mtime and
// ctime: a library swapped in with the same size and mtime is a new
// inode or a new ctime), so a command pays the fork only for a library not
// seen since it last changed. (A library whose own dependencies
// are later replaced keeps its verdict until it is rebuilt or touched.)
#pragma once

#include <functional>
#include <optional>
#include <string>

namespace softservo::host {

struct ProbeVerdict {
  bool safe = false;     // loading returned (successfully or with a clean failure)
  std::string reason;    // when not safe: one printable line
  std::string findings;  // when safe: what `scan` returned in the child
  // False when the verdict may say more of the moment than of the library:
  // a probe that ran out of time (a loaded machine, a cold disk, a child
  // starved at a low priority) or could not start. Such a verdict is not
  // cached; the next command probes again.
  bool lasting = true;
};

// Runs `scan` in a child process and waits for it at most `timeout_s`. What
// it returns comes back as the findings (at most 1 MiB); the child's stderr
// is kept for the reason (its first line).
ProbeVerdict probe_in_child(const std::function<std::string()>& scan, double timeout_s);

// How long a probe waits for its child: SOFTSERVO_PLUGIN_PROBE_TIMEOUT
// seconds (a positive number), else 10 s. A malformed value is named in a
// warning, once, and the default used.
double probe_timeout_s();

// True unless SOFTSERVO_PLUGIN_PROBE=off, which skips the child (for a
// debugger on a plugin's static constructors): the host then loads every
// library itself.
bool probing_enabled();

// The verdict for `path`: from the cache when the file is unchanged and
// `usable(findings)` accepts what the cache holds, else probed
// (probe_in_child, probe_timeout_s()) and, when lasting, stored.
ProbeVerdict probe_library(const std::string& path, const std::function<std::string()>& scan,
                           const std::function<bool(const std::string&)>& usable);

// The first non-empty line of `text`, printable ASCII only (a corrupt
// library's dlerror may carry raw bytes), at most 200 characters.
std::string printable_line(const std::string& text);

// The cache file: $XDG_CACHE_HOME/softservo/plugin-probe.tsv, else under
// $HOME/.cache; empty when neither is set (then nothing is cached).
std::string probe_cache_path();

}  // namespace softservo::host
