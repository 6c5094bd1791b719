#include "run/csv_log.hpp"

#include "softservo/error.hpp"

#include <charconv>
#include <cmath>
#include <cstring>

namespace softservo::host {

CsvLog::~CsvLog() { close(); }

void CsvLog::open(const std::string& path, const std::vector<std::string>& columns) {
  close();
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw Error("cannot write " + path + ": " + std::strerror(errno));
  columns_ = columns.size();
  std::string header;
  for (std::size_t i = 0; i < columns.size(); ++i) header += (i ? "," : "") + columns[i];
  header += "\n";
  std::fwrite(header.data(), 1, header.size(), file_);
  std::fflush(file_);
  line_.assign(columns_ * 26 + 2, '\0');  // %.17g of a double fits in 25 chars
  used_ = 0;
  pushed_ = 0;
}

void CsvLog::push(double v) {
  if (!file_ || pushed_ >= columns_) return;
  if (pushed_) line_[used_++] = ',';
  char* at = line_.data() + used_;
  if (std::isfinite(v)) {
    // The text of printf's %.10g, without snprintf's cost: the log is
    // written in the control thread every cycle (bench_host_cycle: 15.0 ->
    // 8.1 us per cycle with log.csv on; the per-row flush is ~3.5 us of it).
    const auto r = std::to_chars(at, at + 25, v, std::chars_format::general, 10);
    used_ += static_cast<std::size_t>(r.ptr - at);
  } else {
    const char* text = std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
    const std::size_t n = std::strlen(text);
    std::memcpy(at, text, n);
    used_ += n;
  }
  ++pushed_;
}

void CsvLog::end_row() {
  if (!file_) return;
  // A short row (a bug in the caller) is padded so the file stays rectangular.
  while (pushed_ < columns_) push(std::nan(""));
  line_[used_++] = '\n';
  std::fwrite(line_.data(), 1, used_, file_);
  std::fflush(file_);
  used_ = 0;
  pushed_ = 0;
}

void CsvLog::close() {
  if (file_) std::fclose(file_);
  file_ = nullptr;
}

}  // namespace softservo::host
