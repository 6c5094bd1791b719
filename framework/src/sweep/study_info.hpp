// DIR/study.json: which study, and which shard of it, a sweep's output
// directory holds. A resumed sweep reads it to know the directory is its
// own; `sweep merge` reads it to know its inputs are shards of one study
// and whether each is complete.
//
//   {"name": "robustness", "study": "studies/robustness.toml",
//    "shard": 2, "shards": 8, "cases_in_study": 400, "cases_in_shard": 50}
#pragma once

#include <optional>
#include <string>

namespace softservo::host {

struct StudyInfo {
  std::string name;   // the study's name
  std::string study;  // the study file, as the sweep was given it
  int shard = 1, shards = 1;
  long long cases_in_study = -1, cases_in_shard = -1;  // -1: not recorded
};

// Written whole or not at all (util/checked_file.hpp): a sweep stopped by a
// full disk leaves the earlier study.json or none, never an empty one.
// Throws OutputError.
void write_study_info(const std::string& dir, const StudyInfo& info);

// nullopt when DIR has no study.json. Throws Error when it is there but
// is not a study.json a sweep wrote (not a regular file, too large, not
// JSON, a field of the wrong type), naming the file.
std::optional<StudyInfo> read_study_info(const std::string& dir);

}  // namespace softservo::host
