#include "run/csv_log.hpp"

#include "softservo/csv.hpp"
#include "softservo/error.hpp"
#include "util/checked_file.hpp"

#include <fcntl.h>
#include <sys/uio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>

namespace softservo::host {

namespace {

// Writes all of [data, data + n) (retrying short writes and EINTR).
bool write_all(int fd, const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

}  // namespace

CsvLog::~CsvLog() { close(); }

void CsvLog::open(const std::string& path, const std::vector<std::string>& columns) {
  close();
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw OutputError("cannot write " + path + ": " + std::strerror(errno));
  path_ = path;
  columns_ = columns.size();
  // A component may name a column with a comma or a quote: quoted then, as
  // every reader (softservo/csv.hpp) expects.
  std::string header = csv::join(columns) + "\n";
  if (!write_all(fd_, header.data(), header.size())) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    throw OutputError("cannot write " + path + ": " + std::strerror(e));
  }
  slot_bytes_ = columns_ * 26 + 2;  // %.10g of a double fits in 25 chars, plus ',' or '\n'
  ring_.assign(kBufferRows * slot_bytes_, '\0');
  length_.assign(kBufferRows, 0);
  head_ = 0;
  tail_ = 0;
  used_ = 0;
  pushed_ = 0;
  stalls_ = 0;
  closing_ = false;
  write_errno_ = 0;
  writer_ = std::thread([this] { writer_main(); });
}

void CsvLog::push(double v) {
  if (fd_ < 0 || pushed_ >= columns_) return;
  char* line = slot(head_.load(std::memory_order_relaxed));
  if (pushed_) line[used_++] = ',';
  char* at = line + used_;
  if (std::isfinite(v)) {
    // The text of printf's %.10g, without snprintf's cost: the log is
    // written in the control thread every cycle (bench_host_cycle).
    const auto r = std::to_chars(at, at + 25, v, std::chars_format::general, 10);
    used_ += static_cast<std::size_t>(r.ptr - at);
  } else {
    const char* text = std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
    const std::size_t n = std::strlen(text);
    std::memcpy(at, text, n);  // NOLINT(bugprone-not-null-terminated-result): a field of the row, not a C string
    used_ += n;
  }
  ++pushed_;
}

void CsvLog::end_row() {
  if (fd_ < 0) return;
  // A short row (a bug in the caller) is padded so the file stays rectangular.
  while (pushed_ < columns_) push(std::nan(""));
  const std::size_t head = head_.load(std::memory_order_relaxed);
  slot(head)[used_++] = '\n';
  length_[head % kBufferRows] = used_;
  used_ = 0;
  pushed_ = 0;
  head_.store(head + 1, std::memory_order_release);
  const std::size_t pending = head + 1 - tail_.load(std::memory_order_acquire);
  if (pending % kWakeRows == 0) wake_writer_.notify_one();  // no system call when the writer is busy
  // The next row needs a free slot: wait for the writer when the ring is full.
  if (pending >= kBufferRows) {
    ++stalls_;
    std::unique_lock lock(mutex_);
    wake_writer_.notify_one();
    row_written_.wait(lock, [&] { return head + 1 - tail_.load(std::memory_order_acquire) < kBufferRows; });
  }
}

void CsvLog::publish(std::size_t written) {
  {
    // Under the mutex, so a loop waiting for a free slot cannot miss it.
    std::lock_guard lock(mutex_);
    tail_.store(written, std::memory_order_release);
  }
  row_written_.notify_one();
}

std::size_t CsvLog::write_pending() {
  const std::size_t tail = tail_.load(std::memory_order_relaxed);
  const std::size_t head = head_.load(std::memory_order_acquire);
  if (!ok()) {  // writes fail (disk full, ...): discard rows rather than block the loop
    publish(head);
    return 0;
  }
  std::size_t done = tail;
  while (done < head && ok()) {
    // One writev per 64 rows (well under IOV_MAX).
    iovec iov[64];
    int n = 0;
    for (std::size_t r = done; r < head && n < 64; ++r, ++n) iov[n] = iovec{slot(r), length_[r % kBufferRows]};
    std::size_t bytes = 0;
    for (int i = 0; i < n; ++i) bytes += iov[i].iov_len;
    ssize_t w;
    do w = ::writev(fd_, iov, n);
    while (w < 0 && errno == EINTR);
    if (w < 0) {
      write_errno_ = errno;
      publish(head);
      break;
    }
    if (static_cast<std::size_t>(w) < bytes) {  // a short write: finish it row by row
      std::size_t skip = static_cast<std::size_t>(w);
      for (int i = 0; i < n && ok(); ++i) {
        const std::size_t len = iov[i].iov_len;
        if (skip >= len) {
          skip -= len;
          continue;
        }
        if (!write_all(fd_, static_cast<const char*>(iov[i].iov_base) + skip, len - skip)) write_errno_ = errno;
        skip = 0;
      }
    }
    done += static_cast<std::size_t>(n);
    publish(done);
  }
  return done - tail;
}

void CsvLog::writer_main() {
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      wake_writer_.wait_for(lock, std::chrono::milliseconds(kWritePeriodMs), [&] {
        return closing_.load() || head_.load(std::memory_order_acquire) - tail_.load() >= kWakeRows;
      });
    }
    write_pending();
    if (closing_.load()) {
      write_pending();  // rows finished before close() set the flag
      return;
    }
  }
}

void CsvLog::close() {
  if (fd_ < 0) return;
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
  }
  wake_writer_.notify_one();
  if (writer_.joinable()) writer_.join();
  ::close(fd_);
  fd_ = -1;
}

std::string CsvLog::write_error() const {
  const int e = write_errno_.load();
  return e == 0 ? std::string() : "cannot write " + path_ + ": " + std::strerror(e);
}

}  // namespace softservo::host
