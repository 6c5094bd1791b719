// Follows a growing CSV file (a run's log.csv, which the host's writer
// thread appends to at least every 20 ms): the header once, then each
// complete new row. A last line without its newline is kept until it is
// complete. No ROS here.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace softservo::telemetry {

class CsvTail {
 public:
  explicit CsvTail(std::string path) : path_(std::move(path)) {}
  ~CsvTail();
  // Opens the file once it exists; false while it does not.
  bool open();
  const std::vector<std::string>& header() const { return header_; }
  // The index of column `name`, or -1.
  int column(const std::string& name) const;
  // Reads what was appended; calls `row(values)` for each complete row.
  template <class F>
  void poll(F row) {
    std::vector<double> values;
    std::string line;
    while (next_line(line)) {
      if (header_.empty()) {
        split_header(line);
        continue;
      }
      parse(line, values);
      row(values);
    }
  }

 private:
  bool next_line(std::string& line);
  void split_header(const std::string& line);
  static void parse(const std::string& line, std::vector<double>& out);
  std::string path_;
  std::FILE* file_ = nullptr;
  std::string pending_;
  std::vector<std::string> header_;
};

}  // namespace softservo::telemetry
