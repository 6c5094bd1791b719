// results.csv: one row per case of a study. The file is the study's record:
// `sweep merge` joins shards from it alone, and the summary and figures are
// drawn from it, so a merged study reads exactly like one run in one go.
//
// Columns: index, id, group, seed, then one per varied key (the TOML text of
// the case's value; empty where the case leaves the base pipeline's value),
// then converged, stop_reason, converge_time_s, init_time_s,
// final_error_norm, wall_time_s (the child process's, s), oracle_converge_time_s,
// time_ratio (converge time / the oracle twin's), failure (why the case did
// not produce a result; empty when it did), command (reproduces the case).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace softservo::host {

struct ResultRow {
  int index = 0;
  std::string id, group, seed;
  std::vector<std::string> values;  // one per ResultsTable::keys
  bool converged = false;
  std::string stop_reason;  // summary.json's, or "failed"
  std::optional<double> converge_time_s, init_time_s, final_error_norm, wall_time_s;
  std::optional<double> oracle_converge_time_s, time_ratio;
  std::string failure;
  std::string command;
};

struct ResultsTable {
  std::vector<std::string> keys;  // the varied keys (the study's columns)
  std::vector<ResultRow> rows;    // by index
};

// Values hold commas, quotes and line breaks (a TOML string, a command): they
// are quoted as softservo/csv.hpp says, which is how the file is read back.
void write_results_csv(const ResultsTable& t, const std::string& path);
// Throws Error naming the file and line of anything malformed.
ResultsTable read_results_csv(const std::string& path);

}  // namespace softservo::host
