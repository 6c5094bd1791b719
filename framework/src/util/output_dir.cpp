#include "util/output_dir.hpp"

#include "softservo/error.hpp"

#include <algorithm>
#include <filesystem>
#include <system_error>

namespace softservo::host {

namespace {

namespace fs = std::filesystem;

// A name against a pattern with at most one '*'.
bool matches(const std::string& name, const std::string& pattern) {
  const auto star = pattern.find('*');
  if (star == std::string::npos) return name == pattern;
  const std::string head = pattern.substr(0, star), tail = pattern.substr(star + 1);
  return name.size() >= head.size() + tail.size() && name.compare(0, head.size(), head) == 0 &&
         name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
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

void collect(const fs::path& dir, const std::string& prefix, const OutputLayout& layout, OutputDirContents& c) {
  std::error_code ec;
  std::vector<fs::directory_entry> entries;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) entries.push_back(*it);
  if (ec) throw Error("cannot read directory " + dir.string() + ": " + ec.message());
  std::sort(entries.begin(), entries.end());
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
    if (plain && any_match(name, layout.files))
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
  static const OutputLayout l{"recording", {"index.csv", "frame_*.png"}, {}, {}};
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
  static const OutputLayout case_dir{
      "case",
      {"config.toml", "log.csv", "summary.json", "first.png", "last.png", "output.txt", "case.json"},
      {{"report", &report_layout()}},
      {}};
  static const OutputLayout cases{"cases", {}, {{"*", &case_dir}}, {}};
  static const OutputLayout l{"study",
                              {"results.csv", "summary.md", "study.json", "axis_*.png", "axis_*.dat", "axis_*.gp"},
                              {{"cases", &cases}},
                              {}};
  return l;
}

}  // namespace softservo::host
