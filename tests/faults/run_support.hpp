// Helpers for the fault and real-time tests: run a pipeline file (with extra
// TOML appended, e.g. [[faults]] tables) in-process, wrap the robots to see
// every command they receive, and read log.csv back.
#pragma once

#include "../text_file.hpp"
#include "config/document.hpp"
#include "plugin/registry.hpp"
#include "run/loop.hpp"
#include "softservo/fault_target.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace softservo::testing {

inline std::string source_path(const std::string& rel) { return std::string(SOFTSERVO_SOURCE_DIR) + "/" + rel; }
inline std::string out_dir(const std::string& name) {
  const std::string d = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/" + name;
  std::filesystem::remove_all(d);
  return d;
}

inline std::unique_ptr<host::Registry> registry() {
  auto r = std::make_unique<host::Registry>();
  r->add_directory(SOFTSERVO_PLUGIN_DIR);
  return r;
}

// Sees every command on its way to the wrapped robot (and passes injected
// faults through to it).
class RecordingRobot final : public Robot, public FaultTarget {
 public:
  explicit RecordingRobot(std::shared_ptr<Robot> inner) : inner_(std::move(inner)) {}
  int dof() const override { return inner_->dof(); }
  void start() override { inner_->start(); }
  void read(VectorRef x) override { inner_->read(x); }
  Status command(VectorCRef u, double dt) override {
    ++commands;
    if (!u.allFinite())
      ++non_finite;
    else
      max_abs = std::max(max_abs, u.cwiseAbs().maxCoeff());
    return inner_->command(u, dt);
  }
  Status stop() override {
    ++stops;
    return inner_->stop();
  }
  double max_velocity() const override { return inner_->max_velocity(); }
  std::vector<std::string> log_columns() const override { return inner_->log_columns(); }
  void log_values(VectorRef out) const override { inner_->log_values(out); }
  std::shared_ptr<Robot> inner() const { return inner_; }
  bool supports_fault(const char* name) const override {
    auto* t = dynamic_cast<FaultTarget*>(inner_.get());
    return t && t->supports_fault(name);
  }
  bool inject_fault(const char* name, double value) override {
    auto* t = dynamic_cast<FaultTarget*>(inner_.get());
    return t && t->inject_fault(name, value);
  }

  long commands = 0, non_finite = 0, stops = 0;
  double max_abs = 0.0;

 private:
  std::shared_ptr<Robot> inner_;
};

struct RunOutcome {
  host::PipelineConfig cfg;
  host::RunResult result;
  std::vector<std::shared_ptr<RecordingRobot>> robots;
  std::string dir;
};

// Runs `config` (a path under the source tree) with `extra` TOML appended and
// --set style `overrides`, writing outputs into test-runs/<name>.
inline RunOutcome run_config(const std::string& config, const std::string& extra,
                             const std::vector<std::string>& overrides, const std::string& name,
                             host::Clock clock = host::Clock::Virtual,
                             std::vector<std::shared_ptr<Observer>> observers = {}) {
  auto reg = registry();
  RunOutcome o;
  const std::string path = source_path(config);
  o.cfg = host::ConfigDocument::parse(read_text(path) + "\n" + extra, path, overrides).resolve(*reg);
  host::RunOptions opt;
  o.dir = out_dir(name);
  opt.out_dir = o.dir;
  opt.clock = clock;
  opt.quiet = true;
  auto p = host::Pipeline::build(o.cfg, *reg, host::BuildPurpose::Run, host::run_context(opt));
  for (auto& slot : p.robots) {
    auto rec = std::make_shared<RecordingRobot>(slot.robot);
    o.robots.push_back(rec);
    slot.robot = rec;
  }
  // Observers of the test's own, after the file's [[observers]].
  for (auto& observer : observers)
    p.observers.push_back(
        host::ObserverSlot{"observers[" + std::to_string(p.observers.size()) + "]", "test", std::move(observer)});
  o.result = host::run_pipeline(p, o.cfg, opt);
  return o;
}

// log.csv, parsed: header names and rows of numbers (nan/inf allowed).
struct Log {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  bool parse_ok = true;
  int col(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return static_cast<int>(i);
    return -1;
  }
  std::vector<double> column(const std::string& name) const {
    std::vector<double> out;
    const int c = col(name);
    if (c < 0) return out;
    for (auto& r : rows) out.push_back(r[static_cast<std::size_t>(c)]);
    return out;
  }
};

inline std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const auto comma = line.find(',', start);
    out.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

inline Log read_log(const std::string& dir) {
  Log log;
  std::ifstream in(dir + "/log.csv");
  std::string line;
  if (!std::getline(in, line)) {
    log.parse_ok = false;
    return log;
  }
  log.columns = split(line);
  while (std::getline(in, line)) {
    const auto cells = split(line);
    if (cells.size() != log.columns.size()) log.parse_ok = false;
    std::vector<double> row;
    for (const auto& c : cells) {
      char* end = nullptr;
      const double v = std::strtod(c.c_str(), &end);
      if (c.empty() || *end) log.parse_ok = false;
      row.push_back(v);
    }
    log.rows.push_back(std::move(row));
  }
  return log;
}

// The checks every faulted run must pass: the log is complete (one parseable
// row per cycle) and no commanded velocity in it exceeds `limit`.
struct LogCheck {
  bool complete = false;
  double max_abs_u = 0.0;
  bool all_finite_u = true;
};
inline LogCheck check_log(const RunOutcome& o, int m) {
  LogCheck c;
  const Log log = read_log(o.dir);
  c.complete = log.parse_ok && static_cast<long>(log.rows.size()) == o.result.cycles;
  for (int i = 0; i < m; ++i)
    for (double u : log.column("u" + std::to_string(i))) {
      if (!std::isfinite(u))
        c.all_finite_u = false;
      else
        c.max_abs_u = std::max(c.max_abs_u, std::abs(u));
    }
  return c;
}

}  // namespace softservo::testing
