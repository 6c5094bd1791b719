// softservo/csv.hpp: the one CSV reader of the host and the plugins, fed what
// users throw at it — quoted fields, CRLF, a byte order mark, blank lines, a
// cut last line, a header only, a binary file, a FIFO, a directory, a file
// over the size limit — and every refusal one line naming the file and line.
#include <softservo/csv.hpp>
#include <softservo/error.hpp>

#include <doctest/doctest.h>

#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace csv = softservo::csv;
namespace fs = std::filesystem;

namespace {

std::string write_file(const std::string& name, const std::string& bytes) {
  const fs::path dir = fs::path(SOFTSERVO_BINARY_DIR) / "test-runs" / "csv";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

using Records = std::vector<std::vector<std::string>>;

// Every record of `bytes`, and whether the last one ended with a line break.
Records read_all(const std::string& bytes, bool* last_terminated = nullptr, csv::Limits limits = {}) {
  csv::Reader in(write_file("in.csv", bytes), limits);
  Records out;
  while (in.next()) {
    out.push_back(in.strings());
    if (last_terminated) *last_terminated = in.terminated();
  }
  return out;
}

// The message of the Error that reading `bytes` throws ("" when none).
std::string error_of(const std::string& bytes, csv::Limits limits = {}) {
  try {
    read_all(bytes, nullptr, limits);
  } catch (const softservo::Error& e) {
    return e.what();
  }
  return {};
}

bool contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

}  // namespace

TEST_CASE("csv: plain records, LF and CRLF alike, the last line with or without its line break") {
  for (const std::string eol : {"\n", "\r\n"}) {
    CAPTURE(eol.size());
    bool terminated = false;
    CHECK(read_all("t,x0\n0,1.5\n0.004,2" + eol, &terminated) == Records{{"t", "x0"}, {"0", "1.5"}, {"0.004", "2"}});
    CHECK(terminated);
    CHECK(read_all("a,b" + eol + "1,2", &terminated) == Records{{"a", "b"}, {"1", "2"}});
    CHECK_FALSE(terminated);  // a cut line: the reader says so, the caller decides
  }
  // Empty fields stay fields; an empty line is no record; CR alone inside a field is data.
  CHECK(read_all("a,,c\n,\n\n\r\nx\ry\n") == Records{{"a", "", "c"}, {"", ""}, {"x\ry"}});
}

TEST_CASE("csv: quoted fields hold commas, quotes and line breaks; the line numbers stay right") {
  csv::Reader in(
      write_file("quoted.csv", "id,command\n1,\"a, b\"\n2,\"say \"\"hi\"\"\"\n3,\"two\r\nlines\"\r\n4,\"\"\n"));
  REQUIRE(in.next());
  CHECK(in.line() == 1);
  REQUIRE(in.next());
  CHECK(in[1] == "a, b");
  REQUIRE(in.next());
  CHECK(in[1] == "say \"hi\"");
  REQUIRE(in.next());
  CHECK(in[1] == "two\r\nlines");
  CHECK(in.line() == 4);
  REQUIRE(in.next());
  CHECK(in.line() == 6);  // the record before spanned two lines
  CHECK(in.size() == 2);
  CHECK(in[1].empty());
  CHECK_FALSE(in.next());
  // What the writer quotes, the reader gives back.
  const std::vector<std::string> fields{"plain", "a,b", "q\"uote", "new\nline", "cr\r", "", "'single'"};
  CHECK(read_all(csv::join(fields) + "\n") == Records{fields});
  CHECK(csv::quote("a,b") == "\"a,b\"");
  CHECK(csv::quote("plain") == "plain");
}

TEST_CASE("csv: a byte order mark, a header only, an empty file") {
  CHECK(read_all("\xEF\xBB\xBFt,x0\n1,2\n") == Records{{"t", "x0"}, {"1", "2"}});
  CHECK(read_all("t,x0,x1\n") == Records{{"t", "x0", "x1"}});
  CHECK(read_all("").empty());
  CHECK(read_all("\n\n\r\n").empty());
  CHECK(read_all("\xEF\xBB\xBF").empty());
}

TEST_CASE("csv: malformed quoting is one line naming the file and the line") {
  const std::string open_quote = error_of("a,b\n1,\"never closed\n2,3\n");
  CHECK(contains(open_quote, "in.csv:2: a quoted field is not closed"));
  const std::string after = error_of("a,b\n1,\"x\"y\n");
  CHECK(contains(after, "in.csv:2: field 2 has text after its closing quote"));
  CHECK(open_quote.find('\n') == std::string::npos);
}

TEST_CASE("csv: bounded — a huge record or a file over the limit is refused before it is read") {
  csv::Limits small;
  small.max_record_bytes = 1024;
  // A binary file has no line breaks: one record that never ends.
  const std::string binary(200000, '\x01');
  const std::string e = error_of(binary, small);
  CHECK(contains(e, "in.csv:1: a record longer than 1 KiB"));
  // The limit is the record's, not the file's: many short lines pass.
  std::string many;
  for (int i = 0; i < 5000; ++i) many += std::to_string(i) + ",x\n";
  CHECK(read_all(many, nullptr, small).size() == 5000);

  csv::Limits tiny_file;
  tiny_file.max_file_bytes = 100;
  const std::string big = error_of(std::string(1000, 'a') + "\n", tiny_file);
  CHECK(contains(big, "in.csv: 1001 bytes, more than the 100 bytes a CSV file may have here"));
}

TEST_CASE("csv: only regular files are read: a missing file, a directory and a FIFO are refused at once") {
  const fs::path dir = fs::path(SOFTSERVO_BINARY_DIR) / "test-runs" / "csv";
  fs::create_directories(dir);
  auto refused = [](const std::string& path) {
    try {
      csv::Reader in(path);
    } catch (const softservo::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(contains(refused((dir / "missing.csv").string()), "cannot read "));
  CHECK(contains(refused((dir / "missing.csv").string()), "No such file"));
  CHECK(contains(refused(dir.string()), "it is a directory"));
  const std::string fifo = (dir / "fifo.csv").string();
  fs::remove(fifo);
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK(contains(refused(fifo), "not a regular file"));  // and no wait for a writer
  fs::remove(fifo);
}

TEST_CASE("csv: parse_number takes what the writers print and nothing else") {
  double v = 0;
  CHECK((csv::parse_number("1.5", v) && v == 1.5));
  CHECK((csv::parse_number("-2.25e-3", v) && v == -2.25e-3));
  CHECK((csv::parse_number("+7", v) && v == 7));
  CHECK((csv::parse_number(" 3 ", v) && v == 3));  // a hand-aligned column
  CHECK((csv::parse_number("nan", v) && std::isnan(v)));
  CHECK((csv::parse_number("inf", v) && v == std::numeric_limits<double>::infinity()));
  CHECK((csv::parse_number("-inf", v) && v == -std::numeric_limits<double>::infinity()));
  CHECK((csv::parse_number("4.940656458e-324", v) && v > 0));  // a subnormal, as %.10g prints it
  CHECK((csv::parse_number("1e999", v) && v == std::numeric_limits<double>::infinity()));
  for (const char* bad : {"", " ", "1.5x", "x", "1,5", "+-1", "--1", "0x10", "1 2"}) {
    CAPTURE(bad);
    CHECK_FALSE(csv::parse_number(bad, v));
  }
  // Every double the log writes (%.10g) reads back as the same text's value.
  for (const double x : {0.1, 1.0 / 3.0, -123456.789, 1e-300, 6.02214076e23}) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", x);
    CHECK((csv::parse_number(buf, v) && v == std::strtod(buf, nullptr)));
  }
}

TEST_CASE("csv: find names a header's column") {
  const std::vector<std::string> header{"index", "t", "file"};
  CHECK(csv::find(header, "file") == 2);
  CHECK(csv::find(header, "missing") == -1);
}
