// `softservo sweep merge DIR... --out DIR`: the shards of one study joined
// into one results.csv, summary and figures, read from the shards' own
// results.csv and study.json alone (docs/studies.md).
//
// Nothing of an input is ever at risk: --out may not be an input, nor lie
// inside one, nor hold one. What is read is checked: a results.csv cut
// short or not a results.csv is refused naming the shard; shards of other
// studies are refused; a shard with fewer rows than its study.json says it
// ran, or a shard missing, is a warning naming it and exit 1 (the merged
// study is incomplete).
#include "cli/commands.hpp"
#include "softservo/error.hpp"
#include "sweep/results_table.hpp"
#include "sweep/study_info.hpp"
#include "sweep/study_report.hpp"
#include "util/checked_file.hpp"
#include "util/messages.hpp"
#include "util/output_dir.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>

namespace softservo::host {

namespace {

namespace fs = std::filesystem;

// The path with every link resolved (as far as it exists).
fs::path real_path(const std::string& p) {
  std::error_code ec;
  fs::path r = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return ec ? fs::absolute(p).lexically_normal() : r;
}

// `inner` is `outer` or lies somewhere below it.
bool within(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin(), o = outer.begin();
  for (; o != outer.end(); ++i, ++o) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

void refuse_out_among_inputs(const std::vector<std::string>& dirs, const std::string& out_dir) {
  const fs::path out = real_path(out_dir);
  for (const auto& d : dirs) {
    const fs::path in = real_path(d);
    if (within(out, in))
      throw Error("--out " + out_dir + (out == in ? " is the input " : " lies inside the input ") + d +
                  ": the merge would replace what it reads; choose another directory");
    if (within(in, out))
      throw Error("--out " + out_dir + " holds the input " + d +
                  ": the merge would replace what it reads; choose another directory");
  }
}

struct Shard {
  std::string dir;
  ResultsTable table;
  std::optional<StudyInfo> info;
};

// Refuses shards of different studies; warns (naming it) of a shard that
// holds fewer cases than it ran. Returns whether every shard is whole.
bool check_shards(const std::vector<Shard>& shards) {
  bool whole = true;
  const Shard& first = shards.front();
  for (const auto& s : shards) {
    if (s.table.keys != first.table.keys)
      throw Error(s.dir + "/results.csv varies other keys than " + first.dir + "/results.csv: not shards of one study");
    if (!s.info) {
      print_warning(s.dir + " has no study.json: whether it is whole cannot be checked");
      continue;
    }
    for (const auto& o : shards)
      if (o.info && (o.info->name != s.info->name || o.info->cases_in_study != s.info->cases_in_study ||
                     o.info->shards != s.info->shards))
        throw Error(o.dir + " holds study '" + o.info->name + "' (" + std::to_string(o.info->cases_in_study) +
                    " cases, " + std::to_string(o.info->shards) + " shards), " + s.dir + " study '" + s.info->name +
                    "' (" + std::to_string(s.info->cases_in_study) + " cases, " + std::to_string(s.info->shards) +
                    " shards): not shards of one study");
    const long long rows = static_cast<long long>(s.table.rows.size());
    if (s.info->cases_in_shard >= 0 && rows < s.info->cases_in_shard) {
      print_warning(
          fmt::format("{} is incomplete: {} of its {} cases in its results.csv", s.dir, rows, s.info->cases_in_shard));
      whole = false;
    }
  }
  return whole;
}

// The rows of every shard, each case once, in study order.
ResultsTable join(std::vector<Shard>& shards) {
  ResultsTable merged;
  merged.keys = shards.front().table.keys;
  std::map<int, std::pair<std::string, std::string>> seen;  // index: id, file
  for (auto& s : shards)
    for (auto& r : s.table.rows) {
      auto [it, fresh] = seen.try_emplace(r.index, r.id, s.dir + "/results.csv");
      if (!fresh) {
        if (it->second.first != r.id)
          throw Error(s.dir + "/results.csv: case " + std::to_string(r.index) + " is " + r.id + " here but " +
                      it->second.first + " in " + it->second.second + ": not shards of one study");
        continue;  // the same case in two shards: keep the first
      }
      merged.rows.push_back(std::move(r));
    }
  std::sort(merged.rows.begin(), merged.rows.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
  return merged;
}

// Whether every shard of the study is among the inputs (said when not).
bool all_shards_present(const std::vector<Shard>& shards) {
  std::set<int> seen;
  int expected = 0;
  for (const auto& s : shards)
    if (s.info) {
      seen.insert(s.info->shard);
      expected = std::max(expected, s.info->shards);
    }
  if (expected == 0 || static_cast<int>(seen.size()) >= expected) return true;
  std::string missing;
  for (int i = 1; i <= expected; ++i)
    if (!seen.count(i)) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
  print_warning(
      fmt::format("{} of {} shards merged (missing: {}); the study is incomplete", seen.size(), expected, missing));
  return false;
}

}  // namespace

int sweep_merge_command(const std::vector<std::string>& dirs, const std::string& out_dir, bool force) {
  try {
    refuse_out_among_inputs(dirs, out_dir);
    std::vector<Shard> shards;
    shards.reserve(dirs.size());
    for (const auto& d : dirs) shards.push_back({d, read_results_csv(d + "/results.csv"), read_study_info(d)});
    const bool whole = check_shards(shards);
    const bool complete = all_shards_present(shards);
    ResultsTable merged = join(shards);
    std::string name;
    for (const auto& s : shards)
      if (s.info && name.empty()) name = s.info->name;
    prepare_output_dir(out_dir, study_layout(), force);
    write_results_csv(merged, out_dir + "/results.csv");
    const std::string summary = write_study_report(merged, name.empty() ? "merged" : name, out_dir);
    std::cout << fmt::format("merged {} directories: {} cases; outputs: {}/results.csv, {}\n", dirs.size(),
                             merged.rows.size(), out_dir, summary);
    return whole && complete ? kExitOk : kExitNotConverged;
  } catch (const OutputError& e) {
    print_error(e.what());
    return kExitNotConverged;
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitUsage;
  }
}

}  // namespace softservo::host
