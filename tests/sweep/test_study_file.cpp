// The study file: expansion into cases, stable ids, and errors at
// file:line:col — in process, no child runs.
#include "sweep/results_table.hpp"
#include "sweep/study.hpp"
#include "sweep_support.hpp"

#include <doctest/doctest.h>

#include <set>

using namespace softservo::host;
using sweeptest::linear_pipeline;
using sweeptest::write_study;

namespace {
std::string error_of(const std::string& path) {
  try {
    load_study(path);
  } catch (const LocatedError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST_CASE("a group's axes make the full grid, once per seed, then its explicit cases") {
  const auto path = write_study("expand", R"([study]
seeds = [1, 2]
[[groups]]
name = "lin"
pipeline = ")" + linear_pipeline() + R"("
set = { "task.duration" = 20.0 }
axes = { "tracker.roll_deg" = [0.0, 30.0, 45.0], "estimator.gain" = [0.01, 0.1] }
[[groups.cases]]
estimator = { plugin = "fixed", matrix = [[2.0, 0.3], [-0.4, 1.5]] }
)");
  const Study s = load_study(path);
  REQUIRE(s.cases.size() == (3 * 2 + 1) * 2);
  CHECK(s.name == "study");
  CHECK(s.columns == std::vector<std::string>{"tracker.roll_deg", "estimator.gain", "estimator"});
  // The first axis varies slowest; the seed fastest.
  CHECK(s.cases[0].varied[0].value == "0.0");
  CHECK(s.cases[0].varied[1].value == "0.01");
  CHECK(*s.cases[0].seed == 1);
  CHECK(*s.cases[1].seed == 2);
  CHECK(s.cases[2].varied[1].value == "0.1");
  CHECK(s.cases[4].varied[0].value == "30.0");
  // Overrides: the group's set, the varied values, the seed.
  const auto o = case_overrides(s, s.cases[3]);
  REQUIRE(o.size() == 4);
  CHECK(o[0].text() == "task.duration=20.0");
  CHECK(o[1].text() == "tracker.roll_deg=0.0");
  CHECK(o[2].text() == "estimator.gain=0.1");
  CHECK(o[3].text() == "task.seed=2");
  CHECK(s.cases.back().varied[0].text() == "estimator={ matrix = [[2.0, 0.3], [-0.4, 1.5]], plugin = 'fixed' }");
  std::set<std::string> ids;
  for (const auto& c : s.cases) {
    CHECK(c.id.rfind("lin-", 0) == 0);
    ids.insert(c.id);
  }
  CHECK(ids.size() == s.cases.size());
  // Ids depend on the values, not on the position: the same study read again gives the same ids.
  CHECK(load_study(path).cases[5].id == s.cases[5].id);
  // The place of a grid case is its first varied value's.
  CHECK(s.cases[0].where.line == 7);
}

TEST_CASE("shards partition the cases") {
  for (int shards : {1, 2, 3, 7}) {
    for (int i = 0; i < 50; ++i) {
      int n = 0;
      for (int k = 1; k <= shards; ++k) n += in_shard(i, k, shards);
      CHECK(n == 1);
    }
  }
}

TEST_CASE("study file errors name file:line:col") {
  const std::string pl = "pipeline = \"" + linear_pipeline() + "\"\n";
  CHECK(error_of(write_study("e1", "[study]\ntimeot_s = 5\n[[groups]]\n" + pl))
            .find("study.toml:2:1: unknown key 'timeot_s' in [study]; did you mean 'timeout_s'?") != std::string::npos);
  CHECK(error_of(write_study("e2", "[[groups]]\n" + pl + "axis = { \"tracker.roll_deg\" = [0.0] }\n"))
            .find("study.toml:3:1: unknown key 'axis' in [[groups]] #1; did you mean 'axes'?") != std::string::npos);
  CHECK(error_of(write_study("e3", "[[groups]]\n" + pl + "axes = { \"tracker.roll_deg\" = [] }\n"))
            .find("study.toml:3:31: [[groups]] #1 axis 'tracker.roll_deg' must be a non-empty list") !=
        std::string::npos);
  CHECK(error_of(write_study("e4", "[[groups]]\npipeline = \"nowhere.toml\"\n"))
            .find("study.toml:2:12: [[groups]] #1 pipeline 'nowhere.toml': no such file") != std::string::npos);
  CHECK(error_of(write_study("e5", "[study]\ntimeout_s = -1\n[[groups]]\n" + pl))
            .find("study.toml:2:13: [study] timeout_s must be a positive number") != std::string::npos);
  CHECK(error_of(write_study("e6", "[[groups]]\n" + pl + "axes = { \"a\" = [1, 1] }\n")).find("listed twice") !=
        std::string::npos);
  CHECK(error_of(write_study("e7", "[[groups]\n")).find("study.toml:1:") != std::string::npos);
  CHECK(error_of(write_study("e8", "[study]\n")).find("no [[groups]]") != std::string::npos);
}

TEST_CASE("results.csv keeps commas and quotes of TOML values through a write and a read") {
  ResultsTable t;
  t.keys = {"estimator", "tracker.roll_deg"};
  ResultRow r;
  r.index = 3;
  r.id = "g-0123abcd";
  r.group = "g";
  r.values = {"{ matrix = [[2.0, 0.3]], plugin = \"fixed\" }", ""};
  r.converged = true;
  r.stop_reason = "converged";
  r.converge_time_s = 1.25;
  r.wall_time_s = 0.1;
  r.command = "softservo run 'a b.toml' --set 'estimator={ plugin = \"fixed\" }'";
  t.rows.push_back(r);
  const std::string path = sweeptest::work_dir("csv") + "/results.csv";
  write_results_csv(t, path);
  const ResultsTable back = read_results_csv(path);
  CHECK(back.keys == t.keys);
  REQUIRE(back.rows.size() == 1);
  CHECK(back.rows[0].values == r.values);
  CHECK(back.rows[0].command == r.command);
  CHECK(*back.rows[0].converge_time_s == 1.25);
  CHECK(!back.rows[0].init_time_s);
}

TEST_CASE("results.csv keeps line breaks of values, reads CRLF, and refuses a cut or malformed file by line") {
  ResultsTable t;
  t.keys = {"task.name"};
  ResultRow r;
  r.index = 0;
  r.id = "g-1";
  r.group = "g";
  r.values = {"\"\"\"two\nlines\"\"\""};  // a TOML multi-line string
  r.stop_reason = "fault: robot, \"x\" out of range";
  r.command = "softservo run a.toml";
  t.rows.push_back(r);
  r.index = 1;
  r.values = {"\"plain\""};
  t.rows.push_back(r);
  const std::string dir = sweeptest::work_dir("csv-lines");
  write_results_csv(t, dir + "/results.csv");
  const ResultsTable back = read_results_csv(dir + "/results.csv");
  REQUIRE(back.rows.size() == 2);
  CHECK(back.rows[0].values == t.rows[0].values);
  CHECK(back.rows[0].stop_reason == t.rows[0].stop_reason);
  CHECK(back.rows[1].index == 1);

  // The same file as a spreadsheet saves it: CRLF line ends.
  std::string text = sweeptest::read_text(dir + "/results.csv"), crlf;
  for (const char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  std::ofstream(dir + "/crlf.csv", std::ios::binary) << crlf;
  const ResultsTable from_crlf = read_results_csv(dir + "/crlf.csv");
  REQUIRE(from_crlf.rows.size() == 2);
  CHECK(from_crlf.rows[1].command == "softservo run a.toml");

  auto error_of = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(dir + "/" + name, std::ios::binary) << bytes;
    try {
      read_results_csv(dir + "/" + name);
    } catch (const softservo::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string header = text.substr(0, text.find('\n') + 1);
  CHECK(error_of("cut.csv", text.substr(0, text.size() - 5)).find("cut.csv:4: the last line is cut short") !=
        std::string::npos);
  CHECK(error_of("cells.csv", header + "0,a,b\n").find("cells.csv:2: 3 cells, the header has") != std::string::npos);
  CHECK(error_of("quote.csv", header + "0,\"open\n").find("quote.csv:2: a quoted field is not closed") !=
        std::string::npos);
  CHECK(error_of("empty.csv", "").find("empty.csv:1: not a results.csv header") != std::string::npos);
  CHECK(read_results_csv(dir + "/" +
                         [&] {
                           std::ofstream(dir + "/header.csv") << header;
                           return std::string("header.csv");
                         }())
            .rows.empty());
}
