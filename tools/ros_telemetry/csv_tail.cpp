#include "csv_tail.hpp"

#include <cstdlib>

namespace softservo::telemetry {

CsvTail::~CsvTail() {
  if (file_) std::fclose(file_);
}

bool CsvTail::open() {
  if (!file_) file_ = std::fopen(path_.c_str(), "r");
  return file_ != nullptr;
}

int CsvTail::column(const std::string& name) const {
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return static_cast<int>(i);
  return -1;
}

bool CsvTail::next_line(std::string& line) {
  if (!file_) return false;
  char buf[8192];
  for (;;) {
    const auto nl = pending_.find('\n');
    if (nl != std::string::npos) {
      line = pending_.substr(0, nl);
      pending_.erase(0, nl + 1);
      return true;
    }
    if (!std::fgets(buf, sizeof buf, file_)) {
      std::clearerr(file_);  // at the end for now: the host appends more
      return false;
    }
    pending_ += buf;
  }
}

void CsvTail::split_header(const std::string& line) {
  std::string cell;
  for (char c : line) {
    if (c == ',') {
      header_.push_back(cell);
      cell.clear();
    } else if (c != '\r') {
      cell += c;
    }
  }
  header_.push_back(cell);
}

void CsvTail::parse(const std::string& line, std::vector<double>& out) {
  out.clear();
  const char* p = line.c_str();
  for (;;) {
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    out.push_back(end == p ? 0.0 : v);
    p = end;
    while (*p && *p != ',') ++p;
    if (*p != ',') break;
    ++p;
  }
}

}  // namespace softservo::telemetry
