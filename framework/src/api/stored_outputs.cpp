// Reading a run or a study back (softservo/host.hpp read_run,
// read_study_results): through the report's reader of runs
// (report/run_data.hpp) and the SDK's CSV reader, so that the library, the
// reports and the Python package read the files one way.
#include "softservo/csv.hpp"
#include "softservo/host.hpp"

#include "report/run_data.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace softservo {

namespace {

std::string whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Record record_of(const host::RunData& run) {
  Record r;
  const auto columns = run.log.columns(run.units());
  for (const auto& c : columns)
    r.columns.push_back({c.name, c.group == host::LogGroup::extra ? "extra" : host::log_group(c.group).prefix, c.i, c.j,
                         c.unit, c.meaning});
  const std::size_t rows = run.rows(), width = r.columns.size();
  r.values.assign(rows * width, std::nan(""));
  for (std::size_t c = 0; c < width; ++c) {
    const auto& values = run.col(r.columns[c].name);
    for (std::size_t i = 0; i < rows && i < values.size(); ++i) r.values[i * width + c] = values[i];
  }
  return r;
}

TableColumn::Type type_of(const std::vector<std::string>& fields) {
  bool all_bool = !fields.empty(), all_number = true;
  double x = 0;
  for (const auto& f : fields) {
    all_bool = all_bool && (f == "true" || f == "false");
    all_number = all_number && (f.empty() || csv::parse_number(f, x));
  }
  if (all_bool) return TableColumn::Type::Bool;
  return all_number ? TableColumn::Type::Number : TableColumn::Type::Text;
}

TableColumn column_of(std::string name, std::vector<std::string> fields) {
  TableColumn c;
  c.name = std::move(name);
  c.type = type_of(fields);
  if (c.type == TableColumn::Type::Text) {
    c.texts = std::move(fields);
    return c;
  }
  for (const auto& f : fields) {
    double x = std::nan("");
    if (c.type == TableColumn::Type::Bool)
      x = f == "true" ? 1.0 : 0.0;
    else if (!f.empty())
      csv::parse_number(f, x);
    c.numbers.push_back(x);
  }
  return c;
}

}  // namespace

StoredRun read_run(const std::string& dir) {
  std::error_code ec;  // a path the system refuses is not a run directory either
  if (!std::filesystem::is_directory(dir, ec)) throw Error(dir + " is not a run directory");
  const host::RunData run = host::load_run(dir);
  StoredRun out;
  out.dir = dir;
  out.summary_json = run.summary_json;
  out.config_toml = whole_file(dir + "/config.toml");
  out.record = record_of(run);
  return out;
}

std::vector<TableColumn> read_study_results(const std::string& study_dir) {
  csv::Reader in(study_dir + "/results.csv");
  if (!in.next()) throw Error(study_dir + "/results.csv is empty");
  const auto header = in.strings();
  std::vector<std::vector<std::string>> fields(header.size());
  while (in.next()) {
    if (in.size() != header.size())
      throw Error(in.where() + ": " + std::to_string(in.size()) + " fields, the header has " +
                  std::to_string(header.size()));
    for (std::size_t c = 0; c < header.size(); ++c) fields[c].emplace_back(in[c]);
  }
  std::vector<TableColumn> out;
  for (std::size_t c = 0; c < header.size(); ++c) out.push_back(column_of(header[c], std::move(fields[c])));
  return out;
}

}  // namespace softservo
