#include "util/output_dir.hpp"

#include "softservo/error.hpp"
#include "util/checked_file.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <set>
#include <string_view>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

namespace softservo::host {

namespace {

namespace fs = std::filesystem;

// A name against a pattern: '#' is one decimal digit, and at most one '*'
// stands for any text.
bool same_chars(std::string_view name, std::string_view pattern) {
  if (name.size() != pattern.size()) return false;
  for (std::size_t i = 0; i < name.size(); ++i)
    if (pattern[i] == '#' ? !std::isdigit(static_cast<unsigned char>(name[i])) : name[i] != pattern[i]) return false;
  return true;
}

bool matches(const std::string& name, const std::string& pattern) {
  const auto star = pattern.find('*');
  if (star == std::string::npos) return same_chars(name, pattern);
  const std::string head = pattern.substr(0, star), tail = pattern.substr(star + 1);
  return name.size() >= head.size() + tail.size() && same_chars(std::string_view(name).substr(0, head.size()), head) &&
         same_chars(std::string_view(name).substr(name.size() - tail.size()), tail);
}

bool any_match(const std::string& name, const std::vector<std::string>& patterns) {
  return std::any_of(patterns.begin(), patterns.end(), [&](const auto& p) { return matches(name, p); });
}

const OutputLayout* subdir_layout(const std::string& name, const OutputLayout& layout) {
  for (const auto& s : layout.subdirs)
    if (matches(name, s.name)) return s.layout;
  return nullptr;
}

// An empty directory (or a tree of them) holds nothing anyone could lose.
bool holds_no_file(const fs::path& dir) {
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (!it->is_directory(ec) || it->is_symlink(ec)) return false;
  return !ec;
}

// The names the manifest of `dir` lists (none when it has none, or when it
// is not a regular file of sane size: then no pattern-named file is own).
std::set<std::string> manifest_of(const fs::path& dir) {
  std::set<std::string> names;
  const ReadResult r = try_read_regular_file((dir / kOutputManifest).string(), kMaxRecordFileBytes, "a manifest");
  std::size_t at = 0;
  while (r.reason.empty() && at < r.text.size()) {
    const std::size_t end = std::min(r.text.find('\n', at), r.text.size());
    if (end > at) names.insert(r.text.substr(at, end - at));
    at = end + 1;
  }
  return names;
}

// Own: a fixed name of the layout, or a pattern's name the manifest lists.
bool own_name(const std::string& name, const OutputLayout& layout, const std::set<std::string>& manifest) {
  if (name == kOutputManifest) return true;
  for (const auto& p : layout.files)
    if (matches(name, p) && (p.find('*') == std::string::npos || manifest.count(name))) return true;
  return false;
}

void collect(const fs::path& dir, const std::string& prefix, const OutputLayout& layout, OutputDirContents& c) {
  std::error_code ec;
  std::vector<fs::directory_entry> entries;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) entries.push_back(*it);
  if (ec) throw Error("cannot read directory " + dir.string() + ": " + ec.message());
  std::sort(entries.begin(), entries.end());
  const std::set<std::string> manifest = manifest_of(dir);
  for (const auto& e : entries) {
    const std::string name = e.path().filename().string();
    std::error_code tec;
    const bool link = e.is_symlink(tec);
    if (!link && e.is_directory(tec)) {
      // Own subdirectories are looked into; no link is ever followed.
      if (const OutputLayout* sub = subdir_layout(name, layout))
        collect(e.path(), prefix + name + "/", *sub, c);
      else if (!holds_no_file(e.path()))
        c.foreign.push_back(prefix + name + "/");
      continue;
    }
    // Only a file (or a link, removed as a link) of an own name is own: a
    // FIFO or device named log.csv is not softservo's.
    const bool plain = e.is_regular_file(tec);  // a link to a file counts (and is removed as a link)
    if (plain && any_match(name, layout.kept)) continue;
    if (plain && own_name(name, layout, manifest))
      c.own.push_back(prefix + name);
    else
      c.foreign.push_back(prefix + name);
  }
}

std::string list(const std::vector<std::string>& names) {
  constexpr std::size_t kShown = 5;
  std::string s;
  for (std::size_t i = 0; i < names.size() && i < kShown; ++i) s += (i ? ", " : "") + names[i];
  if (names.size() > kShown) s += ", and " + std::to_string(names.size() - kShown) + " more";
  return s;
}

// The earlier output's files, then its subdirectories once they are empty
// (deepest first); nothing else.
void remove_own(const fs::path& dir, const OutputDirContents& c) {
  std::vector<fs::path> subdirs;
  for (const auto& rel : c.own) {
    std::error_code ec;
    if (!fs::remove(dir / rel, ec) && ec) throw Error("cannot remove " + (dir / rel).string() + ": " + ec.message());
    for (fs::path p = fs::path(rel).parent_path(); !p.empty(); p = p.parent_path()) subdirs.push_back(dir / p);
  }
  std::sort(subdirs.begin(), subdirs.end(),
            [](const auto& a, const auto& b) { return a.native().size() > b.native().size(); });
  subdirs.erase(std::unique(subdirs.begin(), subdirs.end()), subdirs.end());
  for (const auto& d : subdirs) {
    std::error_code ec;
    if (holds_no_file(d)) fs::remove_all(d, ec);  // only empty directories are left in it
  }
}

}  // namespace

void record_output(const std::string& path) {
  const fs::path p(path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  const std::string manifest = (dir / kOutputManifest).string();
  const std::string line = p.filename().string() + "\n";
  const int fd = ::open(manifest.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd < 0) throw OutputError("cannot write " + manifest + ": " + std::strerror(errno));
  const ssize_t k = ::write(fd, line.data(), line.size());
  const int e = k < 0 ? errno : EIO;
  const bool whole = k == static_cast<ssize_t>(line.size());
  if (::close(fd) != 0 || !whole)
    throw OutputError("cannot write " + manifest + ": " + std::strerror(whole ? errno : e));
}

OutputDirContents inspect_output_dir(const std::string& dir, const OutputLayout& layout) {
  OutputDirContents c;
  std::error_code ec;
  const auto st = fs::status(dir, ec);
  c.exists = fs::exists(st);
  if (!c.exists) return c;
  if (!fs::is_directory(st)) throw Error(dir + " exists and is not a directory; choose another output directory");
  collect(dir, "", layout, c);
  return c;
}

void prepare_output_dir(const std::string& dir, const OutputLayout& layout, bool force) {
  const OutputDirContents c = inspect_output_dir(dir, layout);
  if (!c.exists) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw Error("cannot create directory " + dir + ": " + ec.message());
    return;
  }
  if (c.own.empty()) return;  // nothing of an earlier output: nothing is overwritten
  if (!c.foreign.empty())
    throw Error(dir + " holds an earlier " + layout.what + " (" + list(c.own) +
                ") and files softservo did not write (" + list(c.foreign) +
                "); --force replaces only softservo's own outputs: move those files or choose "
                "another directory");
  if (!force)
    throw Error(dir + " holds an earlier " + layout.what + " (" + list(c.own) +
                "); --force replaces it, or choose "
                "another directory");
  remove_own(dir, c);
}

const OutputLayout& report_layout() {
  static const OutputLayout l{"report", {"report.md", "*.png", "*.dat", "*.gp"}, {}, {}};
  return l;
}

const OutputLayout& recording_layout() {
  // The recorder's own numbering (media/frame_recorder.cpp): a fixed form, not a glob.
  static const OutputLayout l{"recording", {"index.csv", "frame_######.png"}, {}, {}};
  return l;
}

const OutputLayout& run_layout() {
  // report/ is where `softservo report RUN` writes by default; video.avi
  // and frames/ are where media.video and media.record write by default.
  static const OutputLayout l{"run",
                              {"config.toml", "log.csv", "summary.json", "first.png", "last.png", "video.avi"},
                              {{"report", &report_layout()}, {"frames", &recording_layout()}},
                              {"output.txt", "case.json"}};
  return l;
}

const OutputLayout& study_layout() {
  // A case's directory: its run, the child's output and the sweep's record of it.
  static const OutputLayout case_dir{"case",
                                     {"config.toml", "log.csv", "summary.json", "first.png", "last.png", "output.txt",
                                      "case.json", "case.json.partial"},
                                     {{"report", &report_layout()}},
                                     {}};
  static const OutputLayout cases{"cases", {}, {{"*", &case_dir}}, {}};
  static const OutputLayout l{"study",
                              {"results.csv", "summary.md", "study.json", "results.csv.partial", "summary.md.partial",
                               "study.json.partial", "axis_*.png", "axis_*.dat", "axis_*.gp"},
                              {{"cases", &cases}},
                              {}};
  return l;
}

}  // namespace softservo::host
