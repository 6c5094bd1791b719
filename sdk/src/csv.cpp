#include "softservo/csv.hpp"

#include "softservo/error.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>

namespace softservo::csv {

namespace {

constexpr std::size_t kChunk = 1 << 16;

std::string size_text(std::uint64_t bytes) {
  char buf[32];
  if (bytes < (std::uint64_t{1} << 20))
    std::snprintf(buf, sizeof buf, "%llu bytes", static_cast<unsigned long long>(bytes));
  else if (bytes >= (std::uint64_t{1} << 30))
    std::snprintf(buf, sizeof buf, "%.1f GiB", static_cast<double>(bytes) / static_cast<double>(1 << 30));
  else
    std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(bytes) / static_cast<double>(1 << 20));
  return buf;
}

[[noreturn]] void cannot_read(const std::string& path, const std::string& why) {
  throw Error("cannot read " + path + ": " + why);
}

}  // namespace

Reader::Reader(const std::string& path, Limits limits) : path_(path), limits_(limits) {
  // Non-blocking only for the open itself: a FIFO opened for reading would
  // otherwise wait for a writer that may never come.
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd_ < 0) cannot_read(path, std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    cannot_read(path, std::strerror(e));
  }
  const char* refused = S_ISDIR(st.st_mode)    ? "it is a directory"
                        : !S_ISREG(st.st_mode) ? "not a regular file"
                                               : nullptr;
  if (!refused && static_cast<std::uint64_t>(st.st_size) > limits_.max_file_bytes) {
    ::close(fd_);
    fd_ = -1;
    throw Error(path + ": " + size_text(static_cast<std::uint64_t>(st.st_size)) + ", more than the " +
                size_text(limits_.max_file_bytes) + " a CSV file may have here");
  }
  if (refused) {
    ::close(fd_);
    fd_ = -1;
    cannot_read(path, refused);
  }
  ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) & ~O_NONBLOCK);
  buf_ = std::make_unique<char[]>(kChunk);
}

Reader::~Reader() {
  if (fd_ >= 0) ::close(fd_);
}

Reader::Reader(Reader&& o) noexcept
    : path_(std::move(o.path_)),
      limits_(o.limits_),
      fd_(o.fd_),
      buf_(std::move(o.buf_)),
      begin_(o.begin_),
      end_(o.end_),
      eof_(o.eof_),
      first_(o.first_),
      next_line_(o.next_line_),
      line_(o.line_),
      terminated_(o.terminated_),
      text_(std::move(o.text_)),
      ends_(std::move(o.ends_)) {
  o.fd_ = -1;
  fields_.clear();  // views into o's text: the moved-to reader starts at its next record
}

Reader& Reader::operator=(Reader&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(o.path_);
    limits_ = o.limits_;
    fd_ = o.fd_;
    buf_ = std::move(o.buf_);
    begin_ = o.begin_;
    end_ = o.end_;
    eof_ = o.eof_;
    first_ = o.first_;
    next_line_ = o.next_line_;
    line_ = o.line_;
    terminated_ = o.terminated_;
    text_ = std::move(o.text_);
    ends_ = std::move(o.ends_);
    fields_.clear();
    o.fd_ = -1;
  }
  return *this;
}

std::string Reader::where() const { return path_ + ":" + std::to_string(line_); }

bool Reader::fill() {
  if (eof_ || fd_ < 0) return false;
  for (;;) {
    const ssize_t n = ::read(fd_, buf_.get(), kChunk);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) cannot_read(path_, std::strerror(errno));
    if (n == 0) {
      eof_ = true;
      return false;
    }
    begin_ = 0;
    end_ = static_cast<std::size_t>(n);
    if (first_) {
      first_ = false;
      if (end_ >= 3 && std::memcmp(buf_.get(), "\xEF\xBB\xBF", 3) == 0) begin_ = 3;
      if (begin_ == end_) continue;
    }
    return true;
  }
}

bool Reader::take(char c, Scan& st, bool& quoted_any) {
  switch (st) {
    case Scan::field_start:
      if (c == '"') {
        st = Scan::quoted;
        quoted_any = true;
        break;
      }
      st = Scan::unquoted;
      [[fallthrough]];
    case Scan::unquoted:
      if (c == ',') {
        ends_.push_back(text_.size());
        st = Scan::field_start;
      } else if (c == '\n') {
        if (!text_.empty() && text_.back() == '\r' && (ends_.empty() ? text_.size() : text_.size() - ends_.back()) > 0)
          text_.pop_back();  // CRLF: the CR belongs to the line break
        ends_.push_back(text_.size());
        ++next_line_;
        return true;
      } else {
        text_ += c;
      }
      break;
    case Scan::quoted:
      if (c == '"') {
        st = Scan::closed;
      } else {
        text_ += c;
        if (c == '\n') ++next_line_;
      }
      break;
    case Scan::closed:
    case Scan::closed_cr:
      if (c == '"' && st == Scan::closed) {  // "" inside a quoted field: one quote
        text_ += '"';
        st = Scan::quoted;
      } else if (c == ',' && st == Scan::closed) {
        ends_.push_back(text_.size());
        st = Scan::field_start;
      } else if (c == '\n') {
        ends_.push_back(text_.size());
        ++next_line_;
        return true;
      } else if (c == '\r' && st == Scan::closed) {
        st = Scan::closed_cr;
      } else {
        throw Error(where() + ": field " + std::to_string(ends_.size() + 1) +
                    " has text after its closing quote (a quote inside a quoted field is written \"\")");
      }
      break;
  }
  return false;
}

bool Reader::next() {
  for (;;) {
    text_.clear();
    ends_.clear();
    fields_.clear();
    line_ = next_line_;
    terminated_ = true;
    bool quoted_any = false;
    bool at_end = false;
    std::size_t bytes = 0;
    Scan st = Scan::field_start;
    for (bool done = false; !done;) {
      if (begin_ == end_ && !fill()) {
        at_end = true;
        if (st == Scan::field_start && ends_.empty() && text_.empty() && bytes == 0) return false;
        if (st == Scan::quoted) throw Error(where() + ": a quoted field is not closed before the end of the file");
        terminated_ = false;
        ends_.push_back(text_.size());
        break;
      }
      // The unread part of the chunk, byte by byte, until the record ends.
      const char* p = buf_.get() + begin_;
      const char* const stop = buf_.get() + end_;
      while (p < stop) {
        if (take(*p++, st, quoted_any)) {
          done = true;
          break;
        }
      }
      bytes += static_cast<std::size_t>(p - (buf_.get() + begin_));
      begin_ = static_cast<std::size_t>(p - buf_.get());
      if (bytes > limits_.max_record_bytes)
        throw Error(where() + ": a record longer than " + std::to_string(limits_.max_record_bytes >> 10) +
                    " KiB (is this a CSV file?)");
    }
    // An empty line (or one of only CR) is no record.
    if (!quoted_any && ends_.size() == 1 && ends_.front() == 0) {
      if (at_end) return false;
      continue;
    }
    fields_.reserve(ends_.size());
    std::size_t from = 0;
    for (const std::size_t to : ends_) {
      fields_.emplace_back(text_.data() + from, to - from);
      from = to;
    }
    return true;
  }
}

bool parse_number(std::string_view field, double& out) {
  while (!field.empty() && (field.front() == ' ' || field.front() == '\t')) field.remove_prefix(1);
  while (!field.empty() && (field.back() == ' ' || field.back() == '\t')) field.remove_suffix(1);
  if (!field.empty() && field.front() == '+') {
    field.remove_prefix(1);
    if (!field.empty() && field.front() == '-') return false;  // "+-1"
  }
  if (field.empty()) return false;
  const char* const end = field.data() + field.size();
  const auto r = std::from_chars(field.data(), end, out);
  if (r.ptr != end) return false;
  if (r.ec == std::errc::result_out_of_range) {
    // Beyond a double's range (1e999): what strtod makes of it, ±inf or 0.
    const std::string text(field);
    out = std::strtod(text.c_str(), nullptr);
    return true;
  }
  return r.ec == std::errc();
}

std::string quote(std::string_view field) {
  if (field.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(field);
  std::string q = "\"";
  for (const char c : field) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

std::string join(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i) line += ',';
    line += quote(fields[i]);
  }
  return line;
}

int find(const std::vector<std::string>& header, std::string_view name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

}  // namespace softservo::csv
