// [[observers]]: the table is validated like every component table
// (file:line:col, did-you-mean), observer components see every cycle of a
// virtual-time run exactly as log.csv records it, and an observer that
// throws is disabled with one warning while the run goes on.
#include "../text_file.hpp"
#include "config/document.hpp"
#include "run/loop.hpp"
#include "test_support.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

using namespace softservo;
using namespace softservo::host;
using softservo::testing::read_text;

namespace {

// The linear 2-DOF task, with `extra` appended (an [[observers]] table).
std::string linear_task(const std::string& extra) {
  return read_text(softservo::testing::source_path("configs/linear_point_2dof.toml")) + "\n" + extra;
}

// Line of the appended text's first line in linear_task().
int first_extra_line() {
  const std::string base = read_text(softservo::testing::source_path("configs/linear_point_2dof.toml"));
  return static_cast<int>(std::count(base.begin(), base.end(), '\n')) + 2;
}

const Registry& registry() {
  static const auto r = [] {
    auto reg = softservo::testing::build_registry();
    reg->add_directory(SOFTSERVO_TEST_PLUGIN_DIR);
    return reg;
  }();
  return *r;
}

std::string error_of(const std::string& text) {
  try {
    auto cfg = ConfigDocument::parse(text, "pipe.toml").resolve(registry());
    Pipeline::build(cfg, registry());
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::vector<std::string> split(const std::string& line, char sep = ',') {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, sep)) out.push_back(field);
  return out;
}

struct Run {
  RunResult result;
  std::string err;  // what the run printed on stderr
};

// Runs the text in virtual time into `dir`, capturing stderr.
Run run_text(const std::string& text, const std::string& dir, const std::vector<std::string>& overrides = {}) {
  std::filesystem::remove_all(dir);
  auto cfg = ConfigDocument::parse(text, "pipe.toml", overrides).resolve(registry());
  auto p = Pipeline::build(cfg, registry());
  RunOptions opt;
  opt.out_dir = dir;
  opt.quiet = true;
  std::stringstream captured;
  auto* old = std::cerr.rdbuf(captured.rdbuf());
  Run r;
  try {
    r.result = run_pipeline(p, cfg, opt);
  } catch (...) {
    std::cerr.rdbuf(old);
    throw;
  }
  std::cerr.rdbuf(old);
  r.err = captured.str();
  return r;
}

std::string test_dir(const std::string& name) { return std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/" + name; }

}  // namespace

TEST_CASE("[[observers]] resolves like the other component tables") {
  const std::string rec = test_dir("observer-config.txt");
  SUBCASE("a good table") {
    auto cfg = ConfigDocument::parse(linear_task("[[observers]]\nplugin = \"test.recorder\"\npath = \"" + rec + "\"\n"),
                                     "pipe.toml")
                   .resolve(registry());
    REQUIRE(cfg.observers.size() == 1);
    CHECK(cfg.observers[0].table == "observers[0]");
    CHECK(cfg.observers[0].kind == Kind::Observer);
    CHECK(cfg.observers[0].params.values().at("frame") == Value(false));  // default filled
    CHECK(cfg.resolved_toml.find("[[observers]]") != std::string::npos);
    auto p = Pipeline::build(cfg, registry());
    REQUIRE(p.observers.size() == 1);
    CHECK(p.observers[0].plugin == "test.recorder");
  }
  SUBCASE("none is fine") {
    auto cfg = ConfigDocument::parse(linear_task(""), "pipe.toml").resolve(registry());
    CHECK(cfg.observers.empty());
  }
  const int line = first_extra_line();
  const std::string at = "pipe.toml:" + std::to_string(line + 2) + ":1: ";
  SUBCASE("an unknown key, with a suggestion") {
    CHECK(error_of(linear_task("[[observers]]\nplugin = \"test.recorder\"\npaht = \"x\"\n")) ==
          at + "unknown key 'paht' in [observers[0]] (test.recorder); did you mean 'path'?");
  }
  SUBCASE("a wrong type at its value") {
    CHECK(error_of(linear_task("[[observers]]\nplugin = \"test.recorder\"\npath = \"x\"\nframe = 3\n"))
              .find("pipe.toml:" + std::to_string(line + 3) + ":9: [observers[0]] (test.recorder) frame") == 0);
  }
  SUBCASE("a missing required key") {
    CHECK(error_of(linear_task("[[observers]]\nplugin = \"test.recorder\"\n")).find("missing required key 'path'") !=
          std::string::npos);
  }
  SUBCASE("a component of another kind") {
    CHECK(error_of(linear_task("[[observers]]\nplugin = \"broyden\"\n"))
              .find("pipe.toml:" + std::to_string(line + 1) + ":10: 'broyden' is an estimator, not an observer") == 0);
  }
  SUBCASE("an unknown observer, with a suggestion") {
    CHECK(error_of(linear_task("[[observers]]\nplugin = \"test.recordr\"\n"))
              .find("unknown observer 'test.recordr'; did you mean 'test.recorder'?") != std::string::npos);
  }
  SUBCASE("no plugin key") {
    CHECK(error_of(linear_task("[[observers]]\npath = \"x\"\n")) ==
          "pipe.toml:" + std::to_string(line) + ":1: [observers[0]] needs a 'plugin' key naming an observer");
  }
  SUBCASE("a misspelt table name") {
    CHECK(error_of(linear_task("[[obsevers]]\nplugin = \"test.recorder\"\n"))
              .find("unknown table 'obsevers'; did you mean 'observers'?") != std::string::npos);
  }
  SUBCASE("a single table instead of an array") {
    CHECK(error_of(linear_task("[observers]\nplugin = \"test.recorder\"\n"))
              .find("'observers' must be an array of tables: write [[observers]]") != std::string::npos);
  }
}

TEST_CASE("an observer sees every cycle of a virtual-time run as log.csv records it") {
  const std::string dir = test_dir("observer-record");
  const std::string rec = test_dir("observer-record.txt");
  // Test motions first (the estimator's initialisation phase), then control.
  const Run r = run_text(linear_task("[[observers]]\nplugin = \"test.recorder\"\npath = \"" + rec + "\"\n"), dir,
                         {"estimator.explore=\"test_motions\""});
  CHECK(r.result.converged);
  CHECK(r.err.find("warning") == std::string::npos);

  std::ifstream log(dir + "/log.csv");
  std::string header, line;
  std::getline(log, header);
  const auto cols = split(header);
  auto col = [&](const std::string& name) {
    const auto it = std::find(cols.begin(), cols.end(), name);
    REQUIRE_MESSAGE(it != cols.end(), name);
    return static_cast<std::size_t>(it - cols.begin());
  };
  std::vector<std::vector<std::string>> rows;
  while (std::getline(log, line)) rows.push_back(split(line));

  std::ifstream seen(rec);
  std::vector<std::vector<std::string>> cycles;
  std::vector<std::string> start, finish;
  while (std::getline(seen, line)) {
    auto f = split(line);
    if (f[0] == "cycle")
      cycles.push_back(f);
    else if (f[0] == "start")
      start = f;
    else if (f[0] == "finish")
      finish = f;
  }
  REQUIRE(start.size() == 4);
  CHECK(start[2] == "initialising");
  CHECK(start[3] == "-1");
  REQUIRE(cycles.size() == rows.size());
  CHECK(static_cast<long>(rows.size()) == r.result.cycles);
  REQUIRE(finish.size() == 4);
  CHECK(finish[2] == "stopped");
  CHECK(finish[3] == "converged");

  // m = 2, k = 1: cycle,n,t,state, eta0-1, err0-1, target0-1, u0-1, x0-1, A00..A11, p0-1, H, s0,s1,valid0, frame,
  // overlay
  auto near = [](const std::string& logged, const std::string& observed) {
    const double a = std::stod(logged), b = std::stod(observed);
    return std::abs(a - b) <= 1e-8 * std::max(1.0, std::abs(b));  // the log keeps 10 significant digits
  };
  const std::map<std::string, int> field{{"t", 2},    {"eta0", 4}, {"eta1", 5}, {"err0", 6},   {"err1", 7},
                                         {"u0", 10},  {"u1", 11},  {"x0", 12},  {"x1", 13},    {"A00", 14},
                                         {"A01", 15}, {"A10", 16}, {"A11", 17}, {"p0", 18},    {"p1", 19},
                                         {"H", 20},   {"s0", 21},  {"s1", 22},  {"valid0", 23}};
  int mismatches = 0;
  std::map<std::string, int> states;
  for (std::size_t n = 0; n < rows.size(); ++n) {
    const auto& c = cycles[n];
    REQUIRE(c.size() == 26);
    CHECK(c[1] == std::to_string(n));
    ++states[c[3]];
    const int phase = std::stoi(rows[n][col("phase")]);
    const char* expected_state = phase == 0 ? "initialising" : phase == 1 ? "controlling" : "holding";
    if (c[3] != expected_state) ++mismatches;
    for (const auto& [name, at] : field)
      if (!near(rows[n][col(name)], c[static_cast<std::size_t>(at)])) {
        if (++mismatches < 5)
          MESSAGE("cycle " << n << " " << name << ": log " << rows[n][col(name)] << ", observer " << c[at]);
      }
    CHECK(c[8] == "340");  // target, the [[features]] target
    CHECK(c[24] == "-2");  // no frame asked for
    CHECK(c[25] == "-1");  // no overlay asked for
  }
  CHECK(mismatches == 0);
  CHECK(states["initialising"] > 0);
  CHECK(states["controlling"] > 0);
  MESSAGE(rows.size() << " cycles compared with log.csv; states: initialising " << states["initialising"]
                      << ", controlling " << states["controlling"] << ", holding " << states["holding"]);
}

TEST_CASE("an observer that asks for the overlay gets it 30 times a second of loop time without a camera") {
  const std::string rec = test_dir("observer-overlay.txt");
  const Run r = run_text(
      linear_task("[[observers]]\nplugin = \"test.recorder\"\npath = \"" + rec + "\"\noverlay = true\nframe = true\n"),
      test_dir("observer-overlay"));
  std::ifstream seen(rec);
  std::string line;
  long cycles = 0, overlays = 0, frames = 0;
  while (std::getline(seen, line)) {
    auto f = split(line);
    if (f[0] != "cycle") continue;
    ++cycles;
    if (f.back() == "640") ++overlays;
    if (f[f.size() - 2] != "-2") ++frames;  // the linear world has no camera: frame stays null
  }
  CHECK(frames == 0);
  const double seconds = r.result.time_s;
  CHECK(overlays == doctest::Approx(seconds * 30.0).epsilon(0.05));
  MESSAGE(overlays << " overlays in " << cycles << " cycles (" << seconds << " s of loop time)");
}

TEST_CASE("an observer that throws is disabled with one warning; the run and the other observers go on") {
  const std::string rec = test_dir("observer-beside-throwing.txt");
  const std::string reference = test_dir("observer-reference");
  const Run plain = run_text(linear_task(""), reference);
  for (const char* hook : {"on_start", "on_cycle", "on_finish"}) {
    CAPTURE(hook);
    const Run r =
        run_text(linear_task(std::string("[[observers]]\nplugin = \"test.throwing_observer\"\nhook = \"") + hook +
                             "\"\nat = 25\n\n[[observers]]\nplugin = \"test.recorder\"\npath = \"" + rec + "\"\n"),
                 test_dir(std::string("observer-throwing-") + hook));
    CHECK(r.result.converged);
    CHECK(r.result.cycles == plain.result.cycles);  // the run is not changed by it
    CHECK(r.result.final_error == plain.result.final_error);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(r.err.rfind("warning: [observers[0]] (test.throwing_observer) disabled: " + std::string(hook) + " threw: ",
                      0) == 0);
    // The recorder beside it saw the whole run.
    const std::string seen = read_text(rec);
    CHECK(std::count(seen.begin(), seen.end(), '\n') == r.result.cycles + 2);
    CHECK(seen.find("finish,") != std::string::npos);
  }
}
