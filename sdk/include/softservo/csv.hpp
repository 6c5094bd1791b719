// softservo/csv.hpp — the one reader (and the quoting rule) of the
// comma-separated files softservo writes and reads: a run's log.csv, a
// study's results.csv, a recording's index.csv — and whatever a user hands
// in place of one.
//
// The format is RFC 4180 as spreadsheets and Python's csv module write it:
//  * records end with LF or CRLF; the last one may lack its line break
//    (terminated() then says false: a writer that was killed leaves such a
//    line, which a reader of a log drops rather than trusts);
//  * a field that holds a comma, a double quote or a line break is quoted,
//    "" standing for one quote inside; a quoted field may span lines;
//  * a UTF-8 byte order mark before the first record is skipped, and so are
//    empty lines (a hand-edited file often ends with a few).
//
// Bounded: a file larger than Limits::max_file_bytes is refused before
// anything is read, and so is a record longer than Limits::max_record_bytes
// (a binary file has no line breaks), each with one line naming the file,
// the line and the limit. Only regular files are read: a directory, a FIFO
// or a device is refused (a FIFO would block the reader forever).
//
// Every error is a softservo::Error whose what() starts with "PATH:LINE: "
// (or "cannot read PATH: reason").
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace softservo::csv {

struct Limits {
  std::uint64_t max_file_bytes = std::uint64_t{4} << 30;  // 4 GiB: a long run's log, not a disk image
  std::size_t max_record_bytes = std::size_t{1} << 20;    // 1 MiB: some 40 000 numeric columns
};

// Reads a file record by record: nothing but the current record is held.
//
//   csv::Reader in(path);
//   if (!in.next()) throw Error(path + " is empty");
//   const auto header = in.strings();
//   while (in.next()) { ... in[i] ... in.where() ... }
class Reader {
 public:
  // Opens `path` for reading. Throws Error when it cannot be read, is not a
  // regular file or is larger than limits.max_file_bytes.
  explicit Reader(const std::string& path, Limits limits = {});
  ~Reader();
  // A reader moved from holds no record: call next() on the new one.
  Reader(Reader&&) noexcept;
  Reader& operator=(Reader&&) noexcept;
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // Reads the next record; false at the end of the file. Throws Error on a
  // record over the limit, a quote that is not closed before the end of the
  // file, or text between a closing quote and the next comma.
  bool next();

  // The fields of the record next() read, unquoted; valid until the next
  // call of next().
  std::size_t size() const { return fields_.size(); }
  std::string_view operator[](std::size_t i) const { return fields_[i]; }
  const std::vector<std::string_view>& fields() const { return fields_; }
  std::vector<std::string> strings() const { return {fields_.begin(), fields_.end()}; }

  // False when the record ran into the end of the file without a line break.
  bool terminated() const { return terminated_; }
  // The line the record starts on (1-based), and "PATH:LINE" for messages.
  long line() const { return line_; }
  std::string where() const;
  const std::string& path() const { return path_; }

 private:
  // Where the byte scanner is within a record.
  enum class Scan : unsigned char { field_start, unquoted, quoted, closed, closed_cr };

  bool fill();  // reads more of the file into buf_; false at its end
  // One byte of the record into text_/ends_; true when it ends the record.
  bool take(char c, Scan& st, bool& quoted_any);

  std::string path_;
  Limits limits_;
  int fd_ = -1;
  std::unique_ptr<char[]> buf_;
  std::size_t begin_ = 0, end_ = 0;  // the unread part of buf_
  bool eof_ = false;
  bool first_ = true;  // before the first record: a byte order mark may come
  long next_line_ = 1;
  long line_ = 0;
  bool terminated_ = true;
  std::string text_;  // the current record's fields, unquoted, one after the other
  std::vector<std::size_t> ends_;
  std::vector<std::string_view> fields_;
};

// A whole field as a number: what the writers print (%.10g, %.17g, "nan",
// "inf", "-inf"), with an optional leading '+'. False when the field is
// empty, is not a number or has anything after the number.
bool parse_number(std::string_view field, double& out);

// A field as a writer must put it: as it is, or quoted when it holds a
// comma, a double quote, CR or LF.
std::string quote(std::string_view field);
// One record: the fields quoted where needed, joined by commas, without the
// line break.
std::string join(const std::vector<std::string>& fields);

// The index of `name` in a header, or -1.
int find(const std::vector<std::string>& header, std::string_view name);

}  // namespace softservo::csv
