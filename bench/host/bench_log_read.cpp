// Reading a run's log.csv back (report/run_data.hpp's load_run, through the
// SDK's csv::Reader) against the reader it replaced (std::getline, find(',')
// and std::stod per cell), on synthetic logs of two shapes: a 2-coordinate
// point task (30 columns) and a 6-coordinate task with 3 points and an
// extra (101 columns). Best of three; MB/s and rows/s printed, never asserted.
#include "report/run_data.hpp"
#include "run/log_columns.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;
using namespace softservo::host;

// The reader load_run used before the SDK's: one line at a time, split at
// each comma, std::stod per cell.
std::size_t old_reader(const std::string& path) {
  std::ifstream log(path);
  std::string line;
  std::getline(log, line);
  std::vector<std::string> columns;
  for (std::size_t a = 0, b; a <= line.size(); a = b + 1) {
    b = line.find(',', a);
    if (b == std::string::npos) b = line.size();
    columns.push_back(line.substr(a, b - a));
  }
  std::map<std::string, std::vector<double>> data;
  std::vector<std::vector<double>*> cols;
  for (const auto& c : columns) cols.push_back(&data[c]);
  std::size_t rows = 0;
  while (std::getline(log, line)) {
    if (line.empty() || log.eof()) continue;
    std::size_t start = 0;
    for (auto* c : cols) {
      const std::size_t comma = line.find(',', start);
      c->push_back(std::stod(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
      start = comma + 1;
    }
    ++rows;
  }
  return rows;
}

std::string write_log(const std::string& dir, const LogShape& shape, long rows) {
  fs::create_directories(dir);
  const auto names = LogColumns(shape).names();
  std::ofstream out(dir + "/log.csv");
  for (std::size_t i = 0; i < names.size(); ++i) out << (i ? "," : "") << names[i];
  out << "\n";
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> value(-500.0, 500.0);
  char buf[32];
  for (long r = 0; r < rows; ++r) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      std::snprintf(buf, sizeof buf, "%.10g", i == 0 ? 0.004 * static_cast<double>(r) : value(rng));
      out << (i ? "," : "") << buf;
    }
    out << "\n";
  }
  return dir + "/log.csv";
}

template <typename F>
double best_seconds(F&& f) {
  double best = 1e9;
  for (int i = 0; i < 3; ++i) {
    const auto t0 = Clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  return best;
}

}  // namespace

int main() {
  const fs::path root = fs::temp_directory_path() / "softservo-bench-log-read";
  struct Case {
    const char* name;
    LogShape shape;
    long rows;
  };
  const std::vector<Case> cases{{"point task, m = 2, k = 1", LogShape{2, 2, 1, {}}, 200000},
                                {"m = 6, k = 3, one extra", LogShape{6, 6, 3, {"world.force"}}, 60000}};
  std::printf("%-28s %8s %9s %12s %12s %12s\n", "log", "columns", "MB", "load_run MB/s", "old MB/s", "rows/s");
  for (const auto& c : cases) {
    const std::string dir = (root / c.name).string();
    const std::string path = write_log(dir, c.shape, c.rows);
    const double mb = static_cast<double>(fs::file_size(path)) / 1e6;
    std::size_t rows = 0;
    const double now = best_seconds([&] { rows = load_run(dir).rows(); });
    const double before = best_seconds([&] { old_reader(path); });
    std::printf("%-28s %8zu %9.1f %12.1f %12.1f %12.0f\n", c.name, LogColumns(c.shape).names().size(), mb, mb / now,
                mb / before, static_cast<double>(rows) / now);
  }
  fs::remove_all(root);
  return 0;
}
