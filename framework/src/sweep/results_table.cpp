#include "sweep/results_table.hpp"

#include "softservo/error.hpp"

#include <charconv>
#include <fstream>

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

std::optional<double> parse_number(const std::string& s, const std::string& where) {
  if (s.empty()) return std::nullopt;
  double x = 0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  if (ec != std::errc() || end != s.data() + s.size()) throw Error(where + ": '" + s + "' is not a number");
  return x;
}

}  // namespace

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

bool split_csv_record(const std::string& line, std::vector<std::string>& cells) {
  cells.clear();
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"')
        cur += '"', ++i;
      else if (c == '"')
        quoted = false;
      else
        cur += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  cells.push_back(cur);
  return !quoted;
}

void write_results_csv(const ResultsTable& t, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw Error("cannot write " + path);
  std::vector<std::string> header = kBefore;
  header.insert(header.end(), t.keys.begin(), t.keys.end());
  header.insert(header.end(), kAfter.begin(), kAfter.end());
  for (std::size_t i = 0; i < header.size(); ++i) out << (i ? "," : "") << csv_cell(header[i]);
  out << "\n";
  for (const auto& r : t.rows) {
    std::vector<std::string> cells{std::to_string(r.index), r.id, r.group, r.seed};
    for (std::size_t k = 0; k < t.keys.size(); ++k) cells.push_back(k < r.values.size() ? r.values[k] : "");
    for (auto c : {std::string(r.converged ? "true" : "false"), r.stop_reason, number(r.converge_time_s),
                   number(r.init_time_s), number(r.final_error_norm), number(r.wall_time_s),
                   number(r.oracle_converge_time_s), number(r.time_ratio), r.failure, r.command})
      cells.push_back(c);
    for (std::size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << csv_cell(cells[i]);
    out << "\n";
  }
  if (!out) throw Error("cannot write " + path);
}

ResultsTable read_results_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot read " + path + " (is it a study's output directory?)");
  ResultsTable t;
  std::string line;
  std::vector<std::string> header, cells;
  if (!std::getline(in, line) || !split_csv_record(line, header)) throw Error(path + ":1: not a results.csv header");
  const std::size_t fixed = kBefore.size() + kAfter.size();
  if (header.size() < fixed || !std::equal(kBefore.begin(), kBefore.end(), header.begin()) ||
      !std::equal(kAfter.begin(), kAfter.end(), header.end() - static_cast<long>(kAfter.size())))
    throw Error(path + ":1: not a results.csv header (expected index,id,group,seed,...,failure,command)");
  t.keys.assign(header.begin() + static_cast<long>(kBefore.size()), header.end() - static_cast<long>(kAfter.size()));
  long lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    const std::string where = path + ":" + std::to_string(lineno);
    if (!split_csv_record(line, cells)) throw Error(where + ": unterminated quote");
    if (cells.size() != header.size())
      throw Error(where + ": " + std::to_string(cells.size()) + " cells, the header has " +
                  std::to_string(header.size()));
    ResultRow r;
    std::size_t i = 0;
    const auto index = parse_number(cells[i++], where);
    if (!index || *index < 0 || *index != static_cast<int>(*index)) throw Error(where + ": bad index");
    r.index = static_cast<int>(*index);
    r.id = cells[i++];
    r.group = cells[i++];
    r.seed = cells[i++];
    for (std::size_t k = 0; k < t.keys.size(); ++k) r.values.push_back(cells[i++]);
    const std::string conv = cells[i++];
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
