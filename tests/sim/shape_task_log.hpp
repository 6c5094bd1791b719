// What the shape-task tests read from a run's log.csv: rows of named
// columns, the Jacobian Â logged in a row (any size), and the robot's path.
#pragma once

#include <Eigen/Dense>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace simtest {

using LogRow = std::map<std::string, double>;

// log.csv as rows of named columns.
inline std::vector<LogRow> read_log(const std::string& dir) {
  std::ifstream f(dir + "/log.csv");
  std::string line;
  std::getline(f, line);
  std::vector<std::string> names;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) names.push_back(line);
  std::vector<LogRow> rows;
  while (std::getline(f, line)) {
    LogRow row;
    std::stringstream ss(line);
    std::string cell;
    for (std::size_t i = 0; i < names.size() && std::getline(ss, cell, ','); ++i)
      row[names[i]] = std::strtod(cell.c_str(), nullptr);
    rows.push_back(std::move(row));
  }
  return rows;
}

// The matrix logged as columns A<i><j> (row i, column j; A<i>_<j> when m or
// n exceeds 10, as log.csv names them): its size is read from the columns
// there are, so any m × n the log holds.
inline Eigen::MatrixXd jacobian(const LogRow& row) {
  const std::string sep = row.count("A0_0") ? "_" : "";
  const auto column = [&](int i, int j) { return "A" + std::to_string(i) + sep + std::to_string(j); };
  int m = 0, n = 0;
  while (row.count(column(m, 0))) ++m;
  while (row.count(column(0, n))) ++n;
  Eigen::MatrixXd A(m, n);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) A(i, j) = row.at(column(i, j));
  return A;
}

// The robot coordinates x0, x1, ... of a row.
inline Eigen::VectorXd robot_x(const LogRow& row) {
  int n = 0;
  while (row.count("x" + std::to_string(n))) ++n;
  Eigen::VectorXd x(n);
  for (int j = 0; j < n; ++j) x(j) = row.at("x" + std::to_string(j));
  return x;
}

// The robot's path: the sum of ‖x(k+1) − x(k)‖ over the rows.
inline double path_length(const std::vector<LogRow>& log) {
  double sum = 0.0;
  for (std::size_t k = 1; k < log.size(); ++k) sum += (robot_x(log[k]) - robot_x(log[k - 1])).norm();
  return sum;
}

}  // namespace simtest
