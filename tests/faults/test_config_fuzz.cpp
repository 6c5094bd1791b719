// Fuzzing the validation path: 2,000 mutated pipeline files (deleted,
// duplicated, renamed and retyped keys, truncated files, wrong types, huge
// numbers, garbage bytes; integers past 32 and 64 bits, empty arrays and
// tables, deep nesting, huge arrays). Each must either validate or fail
// with an error whose first line is readable and, for a file, carries
// file:line:col; none may crash. Most go through the same code as
// `softservo validate` in-process (parse -> resolve -> build -> point check);
// a sample goes through the binary, which must exit 0 or 2, never by a
// signal. A last class makes one [safety] value invalid: every such mutant
// must be refused, and a sample runs through `softservo run` in virtual
// time, which must never exit 0.
#include "../command_runner.hpp"
#include "config/document.hpp"
#include "plugin/registry.hpp"
#include "run/pipeline.hpp"

#include <doctest/doctest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

#include "../text_file.hpp"

using namespace softservo;
using softservo::testing::read_text;

namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) out.push_back(line);
  return out;
}

std::string join(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

// Lines of the form `key = value`.
std::vector<std::size_t> key_lines(const std::vector<std::string>& lines) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto& l = lines[i];
    if (!l.empty() && l[0] != '#' && l[0] != '[' && l.find('=') != std::string::npos) out.push_back(i);
  }
  return out;
}

const std::array<const char*, 22> kValues{"true",
                                          "\"text\"",
                                          "[1, 2]",
                                          "[[1.0, 2.0], [3.0]]",
                                          "1e308",
                                          "-1e308",
                                          "9223372036854775807",
                                          "-9223372036854775808",
                                          "nan",
                                          "inf",
                                          "-inf",
                                          "0",
                                          "-1",
                                          "[]",
                                          "{}",
                                          "\"\"",
                                          "2024-01-01T00:00:00Z",
                                          "[\"a\", 1]",
                                          "0.0",
                                          "1e-320",
                                          "[1e308, -1e308]",
                                          "{ a = 1 }"};

std::string mutate(const std::string& seed, std::mt19937& rng) {
  auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  auto lines = lines_of(seed);
  const int rounds = 1 + static_cast<int>(pick(3));
  for (int r = 0; r < rounds; ++r) {
    if (lines.empty()) lines.push_back("");
    const auto keys = key_lines(lines);  // again each round: earlier mutations move lines
    switch (pick(13)) {
      case 0:  // delete a key
        if (!keys.empty()) lines[keys[pick(keys.size())]] = "";
        break;
      case 1: {  // duplicate a line (a key or a table header)
        const std::size_t i = pick(lines.size());
        lines.insert(lines.begin() + static_cast<long>(i), lines[i]);
        break;
      }
      case 2: {  // retype a value
        if (keys.empty()) break;
        auto& l = lines[keys[pick(keys.size())]];
        const auto eq = l.find('=');
        if (eq != std::string::npos) l = l.substr(0, eq + 1) + " " + kValues[pick(kValues.size())];
        break;
      }
      case 3: {  // rename a key (a typo)
        if (keys.empty()) break;
        auto& l = lines[keys[pick(keys.size())]];
        const auto eq = l.find('=');
        if (eq != std::string::npos && eq > 0) l.insert(l.begin() + static_cast<long>(pick(eq)), 'x');
        break;
      }
      case 4: {  // huge or tiny numbers in place of every digit run of a line
        auto& l = lines[pick(lines.size())];
        std::string out;
        for (std::size_t i = 0; i < l.size(); ++i) {
          if (std::isdigit(static_cast<unsigned char>(l[i]))) {
            while (i + 1 < l.size() && (std::isdigit(static_cast<unsigned char>(l[i + 1])) || l[i + 1] == '.')) ++i;
            out += pick(2) ? "1e300" : "99999999999";
          } else {
            out += l[i];
          }
        }
        l = out;
        break;
      }
      case 5: {  // garbage bytes
        auto& l = lines[pick(lines.size())];
        const char junk[] = {'\0', '\x01', '"', '[', ']', '{', '=', '\xff', '\\', '\''};
        l.insert(l.begin() + static_cast<long>(pick(l.size() + 1)), junk[pick(sizeof junk)]);
        break;
      }
      case 6: {  // a new unknown key or table
        lines.insert(lines.begin() + static_cast<long>(pick(lines.size() + 1)), pick(2) ? "speed = 3" : "[[faults]]");
        break;
      }
      case 7: {  // move a key into another table
        if (keys.size() < 2) break;
        std::swap(lines[keys[pick(keys.size())]], lines[keys[pick(keys.size())]]);
        break;
      }
      case 8: {  // an integer past 32 or 64 bits, alone or in an array
        if (keys.empty()) break;
        static const char* const kBig[] = {
            "2147483648",           "4294967296",           "4294967295",   "-2147483649",  "9223372036854775807",
            "-9223372036854775808", "18446744073709551616", "[2147483648]", "[4294967296]", "[-1]",
            "[9223372036854775807]"};
        auto& l = lines[keys[pick(keys.size())]];
        const auto eq = l.find('=');
        if (eq != std::string::npos) l = l.substr(0, eq + 1) + " " + kBig[pick(std::size(kBig))];
        break;
      }
      case 9: {  // an empty array or table for a value, or a table emptied of its keys
        if (keys.empty()) break;
        const std::size_t at = keys[pick(keys.size())];
        if (pick(3) == 0) {
          for (std::size_t i = at; i < lines.size() && (lines[i].empty() || lines[i][0] != '['); ++i) lines[i] = "";
          for (std::size_t i = at; i-- > 0 && (lines[i].empty() || lines[i][0] != '[');) lines[i] = "";
        } else {
          auto& l = lines[at];
          const auto eq = l.find('=');
          if (eq != std::string::npos) l = l.substr(0, eq + 1) + (pick(2) ? " []" : " {}");
        }
        break;
      }
      case 10: {  // deep nesting: arrays, inline tables or a dotted header
        static const int kDepth[] = {8, 64, 200, 5000, 50000};
        const int d = kDepth[pick(std::size(kDepth))];
        std::string v;
        switch (pick(3)) {
          case 0:
            v = "x = " + std::string(static_cast<std::size_t>(d), '[') + std::string(static_cast<std::size_t>(d), ']');
            break;
          case 1: {
            v = "x = ";
            for (int i = 0; i < d; ++i) v += "{a=";
            v += "1" + std::string(static_cast<std::size_t>(d), '}');
            break;
          }
          default: {
            v = "[a";
            for (int i = 0; i < d; ++i) v += ".a";
            v += "]";
          }
        }
        if (!keys.empty() && pick(2)) {
          auto& l = lines[keys[pick(keys.size())]];
          const auto eq = l.find('=');
          if (eq != std::string::npos && v[0] == 'x') l = l.substr(0, eq + 1) + v.substr(3);
        } else {
          lines.insert(lines.begin() + static_cast<long>(pick(lines.size() + 1)), v);
        }
        break;
      }
      case 11: {  // a huge array of numbers for a value
        if (keys.empty()) break;
        static const int kLength[] = {1000, 20000, 100000};
        std::string v = " [";
        const int n = kLength[pick(std::size(kLength))];
        for (int i = 0; i < n; ++i) v += (i ? ",1.5" : "1.5");
        v += "]";
        auto& l = lines[keys[pick(keys.size())]];
        const auto eq = l.find('=');
        if (eq != std::string::npos) l = l.substr(0, eq + 1) + v;
        break;
      }
      default:
        break;
    }
  }
  std::string text = join(lines);
  if (pick(6) == 0) text.resize(pick(text.size() + 1));  // truncated file
  return text;
}

struct Outcome {
  bool ok = false;
  std::string first_line;
};

// What `softservo validate` does, in-process.
Outcome validate(const std::string& text, const std::string& name, const host::Registry& reg) {
  Outcome o;
  try {
    auto doc = host::ConfigDocument::parse(text, name);
    auto cfg = doc.resolve(reg);
    auto p = host::Pipeline::build(cfg, reg);
    const int k = p.tracker->point_count();
    if (k >= 0) p.check_points(cfg, k);
    o.ok = true;
  } catch (const std::exception& e) {
    const std::string msg = e.what();
    o.first_line = msg.substr(0, msg.find('\n'));
  }
  return o;
}

std::vector<std::string> seeds() {
  std::vector<std::string> out;
  for (const char* rel : {"configs/linear_point_2dof.toml", "tests/faults/linear_tcp_2dof.toml"})
    out.push_back(read_text(std::string(SOFTSERVO_SOURCE_DIR) + "/" + rel));
  // The faults and safety tables too.
  out.push_back(out.front() +
                "\n[realtime]\npriority = 10\ncpu = 0\n\n[[faults]]\ntype = \"nan\"\nat = 0.5\nsignal = \"u\"\n"
                "\n[[faults]]\ntype = \"hide_marker\"\ncycles = 5\npoints = [0]\n");
  return out;
}

}  // namespace

// An error about a file says where: "fuzz-12.toml:34:5: ...".
bool located(const std::string& first_line, const std::string& name) {
  static const std::regex loc("^[^:]+:[0-9]+:[0-9]+: .+");
  return first_line.rfind(name + ":", 0) == 0 && std::regex_match(first_line, loc);
}

TEST_CASE("2,000 mutated pipeline files: each validates or fails with a one-line located error, none crashes") {
  host::Registry reg;
  reg.add_directory(SOFTSERVO_PLUGIN_DIR);
  const auto seed_texts = seeds();
  for (const auto& s : seed_texts) REQUIRE(validate(s, "seed.toml", reg).ok);
  std::mt19937 rng(20261214);
  int ok = 0, errors = 0;
  for (int i = 0; i < 2000; ++i) {
    const std::string text = mutate(seed_texts[static_cast<std::size_t>(i) % seed_texts.size()], rng);
    const std::string name = "fuzz-" + std::to_string(i) + ".toml";
    const Outcome o = validate(text, name, reg);
    if (o.ok) {
      ++ok;
    } else {
      ++errors;
      CAPTURE(i);
      CAPTURE(text);
      CHECK_FALSE(o.first_line.empty());
      CHECK(o.first_line.size() < 400);
      CAPTURE(o.first_line);
      CHECK(located(o.first_line, name));
    }
  }
  MESSAGE(ok << " mutants valid, " << errors << " refused with an error");
  CHECK(errors > 1000);  // the mutations must actually break most files
}

TEST_CASE("a sample of mutants through `softservo validate`: exit code 0 or 2, error first") {
  host::Registry reg;
  reg.add_directory(SOFTSERVO_PLUGIN_DIR);
  const auto seed_texts = seeds();
  const std::string dir = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/fuzz";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::mt19937 rng(7);
  for (int i = 0; i < 25; ++i) {
    const std::string text = mutate(seed_texts[static_cast<std::size_t>(i) % seed_texts.size()], rng);
    const std::string file = dir + "/mutant-" + std::to_string(i) + ".toml";
    std::ofstream(file, std::ios::binary) << text;
    // A hang is a failure too (timed out), not a stuck test.
    const auto r = testing::run_argv({std::string(SOFTSERVO_BINARY_DIR) + "/bin/softservo", "validate", file}, 60.0);
    const std::string& out = r.output;
    CAPTURE(file);
    CAPTURE(out);
    CHECK(!r.exit.timed_out);
    REQUIRE(r.exit.signal == 0);  // no death by a signal
    const int code = r.exit_code;
    CHECK((code == 0 || code == 2));
    // Warnings may come first (a mutant that drops [safety] max_velocity names
    // its unbounded robot); the verdict is the first other line.
    std::size_t from = 0;
    while (out.compare(from, 9, "warning: ") == 0 && out.find('\n', from) != std::string::npos)
      from = out.find('\n', from) + 1;
    const std::string first = out.substr(from, out.find('\n', from) - from);
    if (code == 2) CHECK(first.rfind("error: ", 0) == 0);
    if (code == 0) CHECK(first.find(": ok") != std::string::npos);
    CHECK(code == (validate(text, file, reg).ok ? 0 : 2));
  }
}

namespace {

// One [safety] value that the host must refuse: each turns a limit off or
// makes it meaningless (a non-positive, infinite or NaN limit, an empty
// value, a wrong count, a wrong type, an empty box).
struct SafetyMutant {
  const char* key;
  const char* value;
};
constexpr SafetyMutant kInvalidSafety[] = {
    {"max_velocity", "0.0"},
    {"max_velocity", "-1.0"},
    {"max_velocity", "nan"},
    {"max_velocity", "inf"},
    {"max_velocity", "-inf"},
    {"max_velocity", "[]"},
    {"max_velocity", "{}"},
    {"max_velocity", "\"fast\""},
    {"max_velocity", "true"},
    {"max_velocity", "[1.0, 2.0, 3.0]"},
    {"max_velocity", "[50.0, -50.0]"},
    {"max_velocity", "[50.0, inf]"},
    {"max_velocity", "[[50.0]]"},
    {"max_velocity", "{ x = 50.0 }"},
    {"max_velocity", "[50.0, nan]"},
    {"max_velocity", "2147483648e400"},
    {"max_acceleration", "0"},
    {"max_acceleration", "-5.0"},
    {"max_acceleration", "inf"},
    {"max_acceleration", "[]"},
    {"max_acceleration", "{}"},
    {"max_acceleration", "nan"},
    {"max_acceleration", "[1.0, 2.0, 3.0]"},
    {"max_condition", "1.0"},
    {"max_condition", "0.5"},
    {"max_condition", "inf"},
    {"max_condition", "nan"},
    {"max_condition", "[]"},
    {"max_condition", "-1e308"},
    {"max_invalid_time", "-1.0"},
    {"max_invalid_time", "inf"},
    {"max_invalid_time", "nan"},
    {"max_invalid_time", "{}"},
    {"box_min", "[]"},
    {"box_min", "-inf"},
    {"box_min", "[nan, 0.0]"},
    {"box_min", "[1.0, 2.0, 3.0]"},
    {"box_max", "inf"},
    {"box_max", "{}"},
    {"box_min", "[10.0, 10.0]\nbox_max = [0.0, 0.0]"},
    {"box_min", "5.0\nbox_max = 5.0"},
};

// The linear seed with one [safety] key set to `value` (replaced where the
// seed has it, added after the header otherwise); a value that goes on to set
// a second key ("[10.0, 10.0]\nbox_max = [0.0, 0.0]") replaces that one too,
// since the seed states its box (a key twice would be another error).
std::string with_safety(std::string text, const SafetyMutant& m) {
  std::string lines = std::string(m.key) + " = " + m.value;
  std::size_t start = 0;
  while (start < lines.size()) {
    const std::size_t end = std::min(lines.find('\n', start), lines.size());
    const std::string line = lines.substr(start, end - start);
    const std::string key = "\n" + line.substr(0, line.find(' ')) + " ";
    if (const auto at = text.find(key, text.find("[safety]")); at != std::string::npos)
      text.replace(at + 1, text.find('\n', at + 1) - at - 1, line);
    else
      text.replace(text.find("[safety]"), 8, "[safety]\n" + line);
    start = end + 1;
  }
  return text;
}

}  // namespace

TEST_CASE("invalid [safety] values: every mutant is refused at its key, and `softservo run` never exits 0") {
  host::Registry reg;
  reg.add_directory(SOFTSERVO_PLUGIN_DIR);
  const std::string seed = seeds().front();
  const std::string dir = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/fuzz-safety";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  int refused = 0, ran = 0;
  for (std::size_t i = 0; i < std::size(kInvalidSafety); ++i) {
    const SafetyMutant& m = kInvalidSafety[i];
    const std::string text = with_safety(seed, m);
    const std::string name = "safety-" + std::to_string(i) + ".toml";
    CAPTURE(m.key);
    CAPTURE(m.value);
    const Outcome o = validate(text, name, reg);
    CHECK_FALSE(o.ok);
    CAPTURE(o.first_line);
    if (!o.ok) ++refused;
    CHECK(located(o.first_line, name));
    // Every third through the binary, as a short virtual-time run.
    if (i % 3 != 0) continue;
    const std::string file = dir + "/" + name;
    std::ofstream(file, std::ios::binary) << text;
    const auto r =
        testing::run_argv({std::string(SOFTSERVO_BINARY_DIR) + "/bin/softservo", "run", file, "--quiet", "--set",
                           "task.duration=0.2", "--force", "--out", dir + "/run-" + std::to_string(i)},
                          60.0);
    const std::string& out = r.output;
    CAPTURE(out);
    REQUIRE(r.exit.signal == 0);
    CHECK(!r.exit.timed_out);
    CHECK(r.exit_code == 2);
    CHECK(out.rfind("error: " + file + ":", 0) == 0);
    ++ran;
  }
  MESSAGE(refused << " of " << std::size(kInvalidSafety) << " invalid safety mutants refused; " << ran
                  << " run through `softservo run`");
}
