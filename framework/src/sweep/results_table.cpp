#include "sweep/results_table.hpp"

#include "softservo/csv.hpp"
#include "softservo/error.hpp"
#include "util/checked_file.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <sstream>

namespace softservo::host {

namespace {

const std::vector<std::string> kBefore{"index", "id", "group", "seed"};
const std::vector<std::string> kAfter{"converged",        "stop_reason", "converge_time_s",        "init_time_s",
                                      "final_error_norm", "wall_time_s", "oracle_converge_time_s", "time_ratio",
                                      "failure",          "command"};

std::string number(const std::optional<double>& x) {
  if (!x) return {};
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, *x);
  return std::string(buf, end);
}

// An empty cell is a value the case did not produce.
std::optional<double> parse_number(const std::string& s, const std::string& where) {
  if (s.empty()) return std::nullopt;
  double x = 0;
  if (!csv::parse_number(s, x)) throw Error(where + ": '" + s + "' is not a number");
  return x;
}

}  // namespace

void write_results_csv(const ResultsTable& t, const std::string& path) {
  std::ostringstream out;
  std::vector<std::string> header = kBefore;
  header.insert(header.end(), t.keys.begin(), t.keys.end());
  header.insert(header.end(), kAfter.begin(), kAfter.end());
  out << csv::join(header) << "\n";
  for (const auto& r : t.rows) {
    std::vector<std::string> cells{std::to_string(r.index), r.id, r.group, r.seed};
    for (std::size_t k = 0; k < t.keys.size(); ++k) cells.push_back(k < r.values.size() ? r.values[k] : "");
    for (const auto& c : {std::string(r.converged ? "true" : "false"), r.stop_reason, number(r.converge_time_s),
                          number(r.init_time_s), number(r.final_error_norm), number(r.wall_time_s),
                          number(r.oracle_converge_time_s), number(r.time_ratio), r.failure, r.command})
      cells.push_back(c);
    out << csv::join(cells) << "\n";
  }
  // Whole or not at all: a merge or a resumed sweep never reads a cut file.
  replace_file_atomically(path, out.str());
}

ResultsTable read_results_csv(const std::string& path) {
  std::error_code ec;  // (a path the system refuses reads as missing)
  if (!std::filesystem::exists(path, ec)) throw Error("cannot read " + path + " (is it a study's output directory?)");
  csv::Reader in(path);
  ResultsTable t;
  if (!in.next()) throw Error(path + ":1: not a results.csv header (the file is empty)");
  const std::vector<std::string> header = in.strings();
  const std::size_t fixed = kBefore.size() + kAfter.size();
  if (header.size() < fixed || !std::equal(kBefore.begin(), kBefore.end(), header.begin()) ||
      !std::equal(kAfter.begin(), kAfter.end(), header.end() - static_cast<long>(kAfter.size())))
    throw Error(in.where() + ": not a results.csv header (expected index,id,group,seed,...,failure,command)");
  t.keys.assign(header.begin() + static_cast<long>(kBefore.size()), header.end() - static_cast<long>(kAfter.size()));
  while (in.next()) {
    const std::string where = in.where();
    // The file is written whole, never appended to: a last line without its
    // line break is a damaged file, not a row to guess at.
    if (!in.terminated()) throw Error(where + ": the last line is cut short (no line break)");
    if (in.size() != header.size())
      throw Error(where + ": " + std::to_string(in.size()) + " cells, the header has " + std::to_string(header.size()));
    const std::vector<std::string> cells = in.strings();
    ResultRow r;
    std::size_t i = 0;
    const auto index = parse_number(cells[i++], where);
    if (!index || *index < 0 || *index != static_cast<int>(*index)) throw Error(where + ": bad index");
    r.index = static_cast<int>(*index);
    r.id = cells[i++];
    r.group = cells[i++];
    r.seed = cells[i++];
    for (std::size_t k = 0; k < t.keys.size(); ++k) r.values.push_back(cells[i++]);
    const std::string& conv = cells[i++];
    if (conv != "true" && conv != "false") throw Error(where + ": converged must be true or false");
    r.converged = conv == "true";
    r.stop_reason = cells[i++];
    r.converge_time_s = parse_number(cells[i++], where);
    r.init_time_s = parse_number(cells[i++], where);
    r.final_error_norm = parse_number(cells[i++], where);
    r.wall_time_s = parse_number(cells[i++], where);
    r.oracle_converge_time_s = parse_number(cells[i++], where);
    r.time_ratio = parse_number(cells[i++], where);
    r.failure = cells[i++];
    r.command = cells[i++];
    t.rows.push_back(std::move(r));
  }
  return t;
}

}  // namespace softservo::host
