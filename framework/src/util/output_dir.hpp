// The directories softservo writes its outputs into (`run --out`, `report
// --out`, `sweep --out`, `run --record`), and the one rule for an earlier
// output found there (without it, a second run into the same --out would
// silently overwrite the first and leave its stale files):
//
// - the directory does not exist, or holds none of this kind's files: it is
//   used as it is (nothing is overwritten);
// - it holds an earlier output: refused (exit 2) unless --force;
// - with --force exactly the earlier output's own files are removed: never
//   a file softservo did not write. A directory that also holds other files
//   is refused even with --force, so no user directory is ever emptied.
//
// What is "own" is decided by name for the fixed names a command writes
// (log.csv, results.csv), and by the directory's manifest for the names a
// pattern stands for (a report's figures, a study's axis_* files): each is
// listed in DIR/.softservo-outputs before it is written (record_output), so
// a `notes.png` the user put next to a report is never taken for a figure.
#pragma once

#include <string>
#include <vector>

namespace softservo::host {

// What one kind of output directory holds: the names it writes (exact, with
// '#' for one digit, or one '*' standing for any text: such a name is own
// only when the directory's manifest lists it) and its own subdirectories, each with its
// own layout. An empty subdirectory is never counted as a file.
struct OutputLayout {
  std::string what;                // "run", "report", "study", "recording"
  std::vector<std::string> files;  // e.g. "log.csv", "axis_*.png"
  struct Subdir {
    std::string name;  // a pattern, as for files
    const OutputLayout* layout;
  };
  std::vector<Subdir> subdirs;
  // Files another softservo command keeps here, neither the earlier output
  // nor the user's: left as they are (a sweep case's output.txt, which its
  // run is writing to, and case.json).
  std::vector<std::string> kept;
};

const OutputLayout& run_layout();     // config.toml, log.csv, summary.json, first/last.png, video.avi, report/, frames/
const OutputLayout& report_layout();  // report.md and its figures (.png, .dat, .gp)
const OutputLayout& study_layout();   // results.csv, summary.md, study.json, axis_* figures, cases/<id>/
const OutputLayout& recording_layout();  // index.csv, frame_NNNNNN.png

// What a directory holds, relative to a layout (paths relative to it,
// subdirectories with a trailing '/').
struct OutputDirContents {
  bool exists = false;
  std::vector<std::string> own;      // files of an earlier output of this kind
  std::vector<std::string> foreign;  // anything else (not an empty directory)
};
// The manifest of a directory's pattern-named outputs.
inline constexpr const char* kOutputManifest = ".softservo-outputs";

// Lists `path`'s file name in the manifest of its directory; called before
// the file is created, so an output cut short by a crash or a full disk is
// still known as softservo's. Throws OutputError (util/checked_file.hpp).
void record_output(const std::string& path);

OutputDirContents inspect_output_dir(const std::string& dir, const OutputLayout& layout);

// Makes `dir` ready for a new output (the rule above); creates it when
// missing. Throws softservo::Error (one line naming the directory, and,
// without `force`, saying that --force replaces it).
void prepare_output_dir(const std::string& dir, const OutputLayout& layout, bool force);

}  // namespace softservo::host
