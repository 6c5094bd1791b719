// A study file: which pipelines to run with which overrides, how often and
// for how long — read and checked like a pipeline file (every error is
// "file:line:col: message", with a suggestion for a misspelt key), and
// expanded into the list of cases it means. docs/studies.md is the reference.
//
//   [study]
//   name = "robustness"       # optional (default: the file's stem)
//   timeout_s = 600           # wall seconds per case before it is killed
//   seeds = [1, 2, 3]         # optional: every case once per task.seed
//
//   [[groups]]                # one base pipeline and what varies around it
//   name = "default"
//   pipeline = "../sim_point_2dof.toml"     # relative to the study file
//   seeds = [1, 2]                          # optional: instead of the study's
//   timeout_s = 60                          # optional: instead of the study's
//   set = { "task.duration" = 40.0 }        # overrides of every case of the group
//   oracle = { estimator = { plugin = "sim.oracle", points = [2] } }  # the twin's overrides
//   axes = { "world.camera.roll_deg" = [0.0, 15.0, 30.0, 45.0] }      # the grid
//   [[groups.cases]]                        # explicit cases, besides the grid
//   "estimator.gain" = 0.05
//
// Overrides are `--set` overrides: a dotted key (quoted, or as nested
// tables) and a TOML value; an inline table replaces the whole table.
#pragma once

#include "config/source_location.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace softservo::host {

// One KEY=VALUE of the study file, and where it is written.
struct StudyOverride {
  std::string key;    // "world.camera.roll_deg"
  std::string value;  // TOML text: "30.0", "'broyden'", "{ plugin = 'fixed', ... }"
  SourceLoc where;
  std::string text() const { return key + "=" + value; }  // as `--set` takes it
};

struct StudyGroup {
  std::string name;
  std::string pipeline;       // as written
  std::string pipeline_path;  // resolved against the study file's directory
  SourceLoc where;
  std::vector<std::int64_t> seeds;    // empty: the study's
  double timeout_s = 0.0;             // s per case; 0: the study's
  std::vector<StudyOverride> set;     // every case of the group
  std::vector<StudyOverride> oracle;  // appended for the oracle twin; empty: no twin
  struct Axis {
    std::string key;
    std::vector<StudyOverride> values;
  };
  std::vector<Axis> axes;                         // in file order
  std::vector<std::vector<StudyOverride>> cases;  // explicit cases
  std::vector<SourceLoc> case_where;
};

// One run the study asks for.
struct StudyCase {
  int index = 0;                      // position in the study (stable: shards and merges order by it)
  std::string id;                     // "<group>-<16 hex>": from the group and the case's overrides and seed
  std::size_t group = 0;              // index into Study::groups
  std::vector<StudyOverride> varied;  // the case's own values (axes or explicit)
  std::optional<std::int64_t> seed;
  SourceLoc where;  // the case's place in the study file (first varied value, or the group)
};

struct Study {
  std::string path;
  std::string name;
  double timeout_s = 600.0;  // s per case, unless its group says otherwise
  std::vector<std::int64_t> seeds;
  std::vector<StudyGroup> groups;
  std::vector<std::string> columns;  // the varied keys of all groups, first-seen order
  std::vector<StudyCase> cases;      // grid then explicit cases, group by group, each per seed
};

// The most cases a study may ask for, checked before any is made (a grid
// of a few axes multiplies fast: 10 axes of 5 values are 10^7 cases).
inline constexpr std::uint64_t kMaxStudyCases = 1'000'000;
// The most varied values the cases may hold together (each case keeps its
// own: a grid of 8 axes of 5 values is 390 625 cases but 3 125 000 values,
// a gigabyte and seconds of expansion from a 268-byte file), checked with
// the cases. The group's `set`, seed and `oracle` are not copied per case.
inline constexpr std::uint64_t kMaxStudyValues = 1'000'000;

// Every override of a case in order, as its run takes them: its group's
// `set`, its varied values, task.seed.
std::vector<StudyOverride> case_overrides(const Study& s, const StudyCase& c);
// Its oracle twin's: the same followed by the group's `oracle` overrides;
// empty when the group has no twin.
std::vector<StudyOverride> twin_overrides(const Study& s, const StudyCase& c);

// Reads and checks the study file (a regular file of at most
// kMaxPipelineFileBytes, util/checked_file.hpp) and expands its cases.
// Throws LocatedError. (The cases' pipelines are checked by plan_study().)
Study load_study(const std::string& path);
// The same from the file's text (`path` names it in messages and is what
// the groups' pipelines are relative to).
Study parse_study(const std::string& text, const std::string& path);

// Which of `count` cases shard `shard` of `shards` runs (1-based): every
// shards-th case, so shards get similar mixtures of the axes.
bool in_shard(int index, int shard, int shards);

}  // namespace softservo::host
