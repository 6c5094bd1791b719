// log.csv: one row per control cycle. The control thread formats each row
// into a slot of a bounded ring and moves on; a writer thread writes the
// finished rows to the file (writev), woken every kWakeRows rows and at
// least every kWritePeriodMs. No system call in the control thread per row.
//
// What survives a stop:
//  * normal end, a fault, SIGINT/SIGTERM (the loop stops and close() runs):
//    every row — close() waits until the writer has written them all.
//  * SIGKILL, a crash, a power cut: the rows already written. At most
//    kBufferRows rows (the ring's capacity) are ever unwritten, so at most
//    the last kBufferRows cycles are lost; at 1 kHz the writer is normally
//    within kWritePeriodMs (about 20 rows) of the loop. The last line may be
//    cut short by the kill; report readers skip a final line without its
//    newline.
// When the ring is full (the disk is slower than the loop) the control
// thread waits for the writer: back-pressure, never a dropped row.
#pragma once

#include "run/log_row.hpp"
#include "softservo/types.hpp"

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace softservo::host {

class CsvLog final : public LogRow {
 public:
  static constexpr std::size_t kBufferRows = 256;  // the ring: the most rows ever unwritten
  static constexpr std::size_t kWakeRows = 32;     // rows that wake the writer early
  static constexpr int kWritePeriodMs = 20;        // the writer writes at least this often

  CsvLog() = default;
  ~CsvLog() override;
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;

  // Opens `path`, writes the header and starts the writer thread. Throws
  // OutputError (util/checked_file.hpp) if it cannot.
  void open(const std::string& path, const std::vector<std::string>& columns);
  bool is_open() const { return fd_ >= 0; }
  std::size_t columns() const { return columns_; }

  // [loop] Row building: push() exactly columns() values, then end_row()
  // hands the line to the writer. No allocation after open().
  using LogRow::push;
  void push(double v) override;
  void end_row() override;
  // Writes every pending row, stops the writer thread and closes the file.
  void close();

  // Times end_row() found the ring full and waited for the writer.
  long stalls() const { return stalls_; }
  // False once a write failed (disk full, ...); the error is in write_error().
  bool ok() const { return write_errno_.load() == 0; }
  std::string write_error() const;

 private:
  void writer_main();
  std::size_t write_pending();        // writer: writes rows [tail, head); returns how many
  void publish(std::size_t written);  // writer: rows before `written` are in the file
  char* slot(std::size_t row) { return ring_.data() + (row % kBufferRows) * slot_bytes_; }

  int fd_ = -1;
  std::string path_;
  std::size_t columns_ = 0;
  std::size_t pushed_ = 0;
  std::size_t slot_bytes_ = 0;
  std::size_t used_ = 0;              // bytes of the row being built (in slot(head_))
  std::vector<char> ring_;            // kBufferRows slots of slot_bytes_
  std::vector<std::size_t> length_;   // bytes of each finished row in its slot
  std::atomic<std::size_t> head_{0};  // rows finished by the loop
  std::atomic<std::size_t> tail_{0};  // rows written by the writer
  std::atomic<bool> closing_{false};
  std::atomic<int> write_errno_{0};
  long stalls_ = 0;
  std::mutex mutex_;  // for the condition variables only
  std::condition_variable wake_writer_, row_written_;
  std::thread writer_;
};

}  // namespace softservo::host
