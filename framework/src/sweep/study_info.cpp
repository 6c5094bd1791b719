#include "sweep/study_info.hpp"

#include "softservo/error.hpp"
#include "util/checked_file.hpp"

#include <nlohmann/json.hpp>

#include <sys/stat.h>

namespace softservo::host {

void write_study_info(const std::string& dir, const StudyInfo& info) {
  const nlohmann::json j{{"name", info.name},
                         {"study", info.study},
                         {"shard", info.shard},
                         {"shards", info.shards},
                         {"cases_in_study", info.cases_in_study},
                         {"cases_in_shard", info.cases_in_shard}};
  replace_file_atomically(dir + "/study.json", j.dump(2) + "\n");
}

std::optional<StudyInfo> read_study_info(const std::string& dir) {
  const std::string path = dir + "/study.json";
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return std::nullopt;
  const std::string text = read_regular_file(path, kMaxRecordFileBytes, "a study.json");
  StudyInfo info;
  try {
    const auto j = nlohmann::json::parse(text);
    info.name = j.at("name").get<std::string>();
    info.study = j.value("study", std::string());
    info.shard = j.value("shard", 1);
    info.shards = j.value("shards", 1);
    info.cases_in_study = j.value("cases_in_study", -1LL);
    info.cases_in_shard = j.value("cases_in_shard", -1LL);
  } catch (const std::exception& e) {
    throw Error(path + ": not a study.json a sweep wrote (" + std::string(e.what()) + ")");
  }
  if (info.shards < 1 || info.shard < 1 || info.shard > info.shards)
    throw Error(path + ": shard " + std::to_string(info.shard) + " of " + std::to_string(info.shards) +
                " is not a shard");
  return info;
}

}  // namespace softservo::host
