#include "report/run_data.hpp"

#include "softservo/csv.hpp"
#include "softservo/error.hpp"
#include "util/checked_file.hpp"
#include "util/unit_format.hpp"

#include <toml++/toml.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

namespace softservo::host {

const std::vector<double>& RunData::col(const std::string& c) const {
  auto it = data.find(c);
  if (it == data.end()) throw Error(dir + "/log.csv has no column '" + c + "'");
  return it->second;
}

bool RunData::has(LogGroup g, int i, int j) const {
  if (i < 0 || j < 0) return false;
  if (log_group(g).size == LogSize::m_by_n ? i >= log.shape().m || j >= log.shape().n : i >= log.size(g)) return false;
  return has(log.name(g, i, j));
}

const std::vector<double>& RunData::col(LogGroup g, int i, int j) const {
  if (has(g, i, j)) return col(log.name(g, i, j));
  const bool matrix = log_group(g).size == LogSize::m_by_n;
  throw Error(dir + "/log.csv has no column " + log_group(g).prefix + "[" + std::to_string(i) +
              (matrix ? "," + std::to_string(j) : std::string()) + "]");
}

int RunData::size(LogGroup g) const {
  if (log_group(g).size == LogSize::m_by_n) {
    for (int i = 0; i < log.shape().m; ++i)
      for (int j = 0; j < log.shape().n; ++j)
        if (!has(g, i, j)) return 0;
    return log.size(g);
  }
  int n = 0;
  while (has(g, n)) ++n;
  return n;
}

std::string RunData::eta_unit(int i, const std::string& fallback) const {
  const auto k = static_cast<std::size_t>(i);
  return k < eta_units.size() ? unit_text(eta_units[k]) : fallback;
}

std::string RunData::x_unit(int i, const std::string& fallback) const {
  const auto k = static_cast<std::size_t>(i);
  return k < x_units.size() && !x_units[k].empty() ? x_units[k] : fallback;
}

std::string RunData::error_label(int i) const {
  std::string l = "Δη_{" + std::to_string(i + 1) + "}";
  if (static_cast<std::size_t>(i) < eta_kinds.size() && !eta_kinds[static_cast<std::size_t>(i)].empty())
    l += " " + eta_kinds[static_cast<std::size_t>(i)];
  if (static_cast<std::size_t>(i) < eta_units.size()) l += " (" + eta_unit(i) + ")";
  return l;
}

namespace {

// From the run's config.toml: the task tolerance, and for runs whose
// summary.json predates the recorded units, the in-tree features' and
// robots' units (plugins/features, plugins/sim).
void read_config(const std::string& dir, RunData& r, bool need_units) {
  toml::table cfg;
  try {
    const ReadResult file = try_read_regular_file(dir + "/config.toml", kMaxPipelineFileBytes, "a config.toml");
    if (!file.reason.empty()) return;  // the figures need no tolerance; units fall back
    cfg = toml::parse(file.text, dir + "/config.toml");
  } catch (const std::exception&) {
    return;
  }
  if (const auto* tol = cfg["task"]["tolerance"].as_array())
    for (const auto& v : *tol)
      if (auto d = v.value<double>()) r.tolerance.push_back(*d);
  if (!need_units) return;
  if (const auto* robots = cfg["robots"].as_array())
    for (const auto& node : *robots) {
      const auto* t = node.as_table();
      if (!t) break;
      const std::string plugin = (*t)["plugin"].value_or(std::string());
      const auto* axes = (*t)["axes"].as_array();
      const std::size_t dof = plugin == "sim.arm" ? (axes ? axes->size() : 2) : plugin == "sim.rotary" ? 1 : 0;
      if (dof == 0) {  // unknown dimension: no labels rather than wrong ones
        r.x_units.clear();
        break;
      }
      for (std::size_t i = 0; i < dof; ++i) r.x_units.emplace_back(plugin == "sim.arm" ? "m" : "rad");
    }
  try {
    const auto* features = cfg["features"].as_array();
    if (!features) return;
    for (const auto& node : *features) {
      const auto* t = node.as_table();
      if (!t) return;
      const std::string plugin = (*t)["plugin"].value_or(std::string());
      int dim = 1;
      std::string unit;
      if (plugin == "point") {
        dim = static_cast<int>((*t)["points"].as_array() ? (*t)["points"].as_array()->size() * 2 : 2);
        unit = "px";
      } else if (plugin == "angle") {
        unit = "rad";
      } else if (plugin == "curvature") {
        unit = "";
      } else if (plugin == "distance") {
        unit = "px";
        if ((*t)["axis"].value_or(std::string("u")) == "both") dim = 2;
      } else {
        r.eta_kinds.clear();
        r.eta_units.clear();
        return;  // unknown dimension: no labels rather than wrong ones
      }
      for (int i = 0; i < dim; ++i) {
        r.eta_kinds.push_back(plugin);
        r.eta_units.push_back(unit);
      }
    }
  } catch (const std::exception&) {
    r.eta_kinds.clear();
    r.eta_units.clear();
  }
}

// log.csv into r.columns and r.data, through the one CSV reader.
void read_log(const std::string& path, const std::string& dir, RunData& r) {
  std::optional<csv::Reader> opened;
  try {
    opened.emplace(path);
  } catch (const Error& e) {
    std::error_code ec;  // (a path the system refuses reads as missing)
    if (!std::filesystem::exists(path, ec)) throw Error("cannot read " + path + " (is " + dir + " a run directory?)");
    throw;
  }
  csv::Reader& in = *opened;
  if (!in.next()) throw Error(path + " is empty");
  r.columns = in.strings();
  std::vector<std::vector<double>*> cols;
  for (const auto& c : r.columns) {
    auto [it, fresh] = r.data.try_emplace(c);
    if (!fresh) throw Error(in.where() + ": the column '" + c + "' appears twice");
    cols.push_back(&it->second);
  }
  r.log = LogColumns::of_header(r.columns);
  while (in.next()) {
    // A last line without its line break was cut short (the run was killed
    // mid-write, run/csv_log.hpp): the rows before it are the log.
    if (!in.terminated()) break;
    if (in.size() != cols.size())
      throw Error(in.where() + ": expected " + std::to_string(cols.size()) + " values, found " +
                  std::to_string(in.size()));
    for (std::size_t i = 0; i < cols.size(); ++i) {
      double v = 0.0;
      if (!csv::parse_number(in[i], v))
        throw Error(in.where() + ": not a number in column '" + r.columns[i] + "': '" +
                    std::string(in[i].substr(0, 40)) + "'");
      cols[i]->push_back(v);
    }
  }
}

}  // namespace

RunSummary load_summary(const std::string& dir) {
  const std::string path = dir + "/summary.json";
  const std::string text = read_regular_file(path, kMaxRecordFileBytes, "a summary.json");
  RunSummary r;
  try {
    const auto j = nlohmann::json::parse(text);
    auto num = [&](const char* key, double& out) {
      if (j.contains(key) && j[key].is_number()) out = j[key];
    };
    r.converged = j.value("converged", false);
    r.stop_reason = j.value("stop_reason", "");
    if (j.contains("task") && j["task"].is_string()) r.task = j["task"];
    num("converge_time_s", r.converge_time);
    num("time_s", r.time);
    num("wall_time_s", r.wall_time);
    num("init_time_s", r.init_time);
    num("final_error_norm", r.final_error_norm);
  } catch (const std::exception& e) {
    throw Error(path + ": " + e.what());
  }
  return r;
}

RunData load_run(const std::string& dir) {
  RunData r;
  r.dir = dir;
  r.name = std::filesystem::path(dir).filename().string();
  if (r.name.empty()) r.name = std::filesystem::path(dir).parent_path().filename().string();
  r.task = r.name;
  read_log(dir + "/log.csv", dir, r);
  if (std::error_code ec; std::filesystem::exists(dir + "/summary.json", ec)) {
    const RunSummary sum = load_summary(dir);
    if (!sum.task.empty()) r.name = sum.task;
    r.converged = sum.converged;
    r.stop_reason = sum.stop_reason;
    r.converge_time = sum.converge_time;
    r.time = sum.time;
    r.wall_time = sum.wall_time;
    r.init_time = sum.init_time;
    r.final_error_norm = sum.final_error_norm;
    r.summary_json = read_regular_file(dir + "/summary.json", kMaxRecordFileBytes, "a summary.json");
    try {
      auto j = nlohmann::json::parse(r.summary_json);
      if (!sum.task.empty()) r.task = sum.task;
      // The units the run's own components declared (run/units.hpp).
      auto strings = [&](const char* key, std::vector<std::string>& out) {
        if (!j.contains(key) || !j[key].is_array()) return;
        for (const auto& v : j[key]) out.push_back(v.is_string() ? v.get<std::string>() : std::string());
      };
      strings("eta_features", r.eta_kinds);
      strings("eta_units", r.eta_units);
      strings("x_units", r.x_units);
    } catch (const std::exception& e) {
      throw Error(dir + "/summary.json: " + e.what());
    }
  }
  read_config(dir, r, r.eta_units.empty());
  const int m = r.size(LogGroup::err), n = r.size(LogGroup::x);
  if (static_cast<int>(r.eta_units.size()) != m || (!r.eta_kinds.empty() && r.eta_kinds.size() != r.eta_units.size())) {
    r.eta_kinds.clear();
    r.eta_units.clear();
  }
  if (static_cast<int>(r.x_units.size()) != n) r.x_units.clear();
  if (r.tolerance.size() == 1) r.tolerance.assign(static_cast<std::size_t>(m), r.tolerance.front());
  if (static_cast<int>(r.tolerance.size()) != m) r.tolerance.clear();
  return r;
}

}  // namespace softservo::host
