// log.csv's one table of columns (run/log_columns.hpp): the header the
// writer puts is the contract of docs/architecture.md §6, byte for byte; the
// readers recover the shape from a header; m and n are kept apart (Â with m
// rows and n columns, x and u with n, η and its kin with m); names stay
// unique beyond ten coordinates; every column has its unit.
#include "report/run_data.hpp"
#include "run/log_columns.hpp"
#include "run/log_schema.hpp"
#include "test_support.hpp"

#include "config/document.hpp"
#include "run/loop.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

using namespace softservo;
using namespace softservo::host;

namespace {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST_CASE("log schema: the header of docs/architecture.md §6, in its order") {
  const LogColumns c(LogShape{2, 2, 1, {"world.force"}});
  CHECK(join(c.names()) ==
        "t,phase,x0,x1,s0,s1,valid0,eta0,eta1,err0,err1,u0,u1,p0,p1,H,A00,A01,A10,A11,z0,z1,etadot0,etadot1,"
        "xdot0,xdot1,cond,near_singular,limited,degenerate,progress,dither,world.force");
  // The table is in the enumeration's order, one row per group.
  const auto& groups = log_groups();
  for (std::size_t i = 0; i < groups.size(); ++i) CHECK(static_cast<std::size_t>(groups[i].group) == i);
  CHECK(groups.back().group == LogGroup::extra);
}

TEST_CASE("log schema: the groups of docs/architecture.md §6's table are the table's, in order") {
  // The first cell of each row of the columns table: `t`, `phase`, `x0..x{m-1}`, ...
  const std::string doc = read(softservo::testing::source_path("docs/architecture.md"));
  const auto start = doc.find("## 6. Run outputs");
  REQUIRE(start != std::string::npos);
  const auto table = doc.find("| columns | meaning |", start);
  REQUIRE(table != std::string::npos);
  std::istringstream lines(doc.substr(table));
  std::string line;
  std::getline(lines, line);  // header
  std::getline(lines, line);  // |---|
  std::vector<std::string> documented;
  while (std::getline(lines, line)) {
    const auto a = line.find_first_not_of(' ');
    if (a == std::string::npos || line[a] != '|') break;
    const std::string cell = line.substr(a + 1, line.find('|', a + 1) - a - 1);
    static const std::regex name("`([A-Za-z_]+)[^`]*`");
    for (auto it = std::sregex_iterator(cell.begin(), cell.end(), name); it != std::sregex_iterator(); ++it)
      documented.push_back((*it)[1]);
  }
  std::vector<std::string> schema;
  for (const auto& g : log_groups())
    if (g.group != LogGroup::extra) schema.push_back(g.prefix);
  CHECK(join(documented) == join(schema));
}

TEST_CASE("log schema: m feature rows and n robot columns are kept apart") {
  const LogColumns c(LogShape{3, 2, 2, {}});
  CHECK(c.size(LogGroup::x) == 2);
  CHECK(c.size(LogGroup::u) == 2);
  CHECK(c.size(LogGroup::xdot) == 2);
  for (const LogGroup g : {LogGroup::eta, LogGroup::err, LogGroup::p, LogGroup::z, LogGroup::etadot})
    CHECK(c.size(g) == 3);
  CHECK(c.size(LogGroup::s) == 4);
  CHECK(c.size(LogGroup::valid) == 2);
  CHECK(join(c.names(LogGroup::A)) == "A00,A01,A10,A11,A20,A21");
  CHECK(c.name(LogGroup::A, 2, 1) == "A21");
  CHECK_THROWS_AS(c.name(LogGroup::A, 1, 2), Error);  // column 2 of 2
  CHECK_THROWS_AS(c.name(LogGroup::x, 2), Error);
  // Read back from its own header: the same shape.
  const LogColumns back = LogColumns::of_header(c.names());
  CHECK(back.shape().m == 3);
  CHECK(back.shape().n == 2);
  CHECK(back.shape().k == 2);
  CHECK(back.shape().extras.empty());
  CHECK(back.names() == c.names());
}

TEST_CASE("log schema: every name is unique, also beyond ten coordinates (A1_11 is not A11_1)") {
  for (const auto& shape : {LogShape{1, 1, 0, {}}, LogShape{10, 10, 3, {}}, LogShape{11, 11, 2, {}},
                            LogShape{12, 3, 1, {}}, LogShape{3, 12, 1, {}}, LogShape{32, 32, 40, {"a.b"}}}) {
    CAPTURE(shape.m);
    CAPTURE(shape.n);
    const LogColumns c(shape);
    const auto names = c.names();
    CHECK(std::set<std::string>(names.begin(), names.end()).size() == names.size());
    // 9 single columns (t, phase, H, cond, near_singular, limited, degenerate, progress, dither), x, u, ẋ, s, valid,
    // the five of η's size, Â, the extras.
    CHECK(static_cast<int>(names.size()) ==
          9 + 3 * shape.n + 3 * shape.k + 5 * shape.m + shape.m * shape.n + static_cast<int>(shape.extras.size()));
    const LogColumns back = LogColumns::of_header(names);
    CHECK(back.shape().m == shape.m);
    CHECK(back.shape().n == shape.n);
    CHECK(back.shape().k == shape.k);
    CHECK(back.shape().extras == shape.extras);
  }
  // Up to ten rows and columns the names are today's; beyond, a separator.
  CHECK(LogColumns(LogShape{10, 10, 0, {}}).name(LogGroup::A, 9, 9) == "A99");
  CHECK(LogColumns(LogShape{11, 2, 0, {}}).name(LogGroup::A, 10, 1) == "A10_1");
  CHECK(LogColumns(LogShape{11, 11, 0, {}}).name(LogGroup::A, 1, 10) == "A1_10");
}

TEST_CASE("log schema: every column's unit follows from the run's units") {
  // η = (px, px, rad), x = (m, rad): Â's entries are η_i per x_j.
  const LogColumns c(LogShape{3, 2, 1, {"world.force"}});
  const auto cols = c.columns(LogUnits{{"px", "px", "rad"}, {"m", "rad"}});
  auto unit = [&](const std::string& name) {
    const auto it = std::find_if(cols.begin(), cols.end(), [&](const LogColumn& col) { return col.name == name; });
    REQUIRE(it != cols.end());
    return it->unit;
  };
  CHECK(unit("t") == "s");
  CHECK(unit("phase") == "");
  CHECK(unit("x0") == "m");
  CHECK(unit("x1") == "rad");
  CHECK(unit("s1") == "px");
  CHECK(unit("eta2") == "rad");
  CHECK(unit("err0") == "px");
  CHECK(unit("u0") == "m/s");
  CHECK(unit("p2") == "rad/s");
  CHECK(unit("A01") == "px/rad");
  CHECK(unit("A20") == "rad/m");
  CHECK(unit("z1") == "px/s");
  CHECK(unit("xdot1") == "rad/s");
  CHECK(unit("cond") == "");
  CHECK_FALSE(unit("H").has_value());            // no single unit
  CHECK_FALSE(unit("world.force").has_value());  // not declared
  // A dimensionless η (curvature): its flow is 1/s, its Jacobian 1/x.
  const auto ratio = log_columns(LogShape{1, 1, 0, {}}, LogUnits{{""}, {"m"}});
  for (const auto& col : ratio) {
    if (col.name == "z0") CHECK(col.unit == "1/s");
    if (col.name == "A00") CHECK(col.unit == "1/m");
  }
  // Units the run did not record are unknown, not guessed.
  for (const auto& col : c.columns())
    if (col.group == LogGroup::eta || col.group == LogGroup::x || col.group == LogGroup::A) CHECK_FALSE(col.unit);
}

TEST_CASE("log schema: the writer's header is the table's, and a run's log reads back by group") {
  auto reg = softservo::testing::build_registry();
  const auto cfg =
      ConfigDocument::load(softservo::testing::source_path("configs/linear_point_2dof.toml"), {"task.duration=0.2"})
          .resolve(*reg);
  auto p = Pipeline::build(cfg, *reg);
  const std::string dir = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/log-schema-linear";
  std::filesystem::remove_all(dir);
  RunOptions opt;
  opt.out_dir = dir;
  opt.quiet = true;
  run_pipeline(p, cfg, opt);
  const RunData r = load_run(dir);
  const LogSchema writer(p, r.log.shape().k);
  // Broyden's own columns come after the host's.
  const std::vector<std::string> extras{"estimator.flow_error", "estimator.exploring", "estimator.updated",
                                        "estimator.noise",      "estimator.weight",    "estimator.provisional",
                                        "estimator.snr"};
  CHECK(writer.columns().shape().extras == extras);
  CHECK(writer.header() == LogColumns(LogShape{p.m, p.m, r.log.shape().k, extras}).names());
  CHECK(r.columns == writer.header());
  CHECK(r.log.shape().extras == extras);
  CHECK(r.size(LogGroup::err) == 2);
  CHECK(r.size(LogGroup::x) == 2);
  CHECK(r.size(LogGroup::A) == 4);
  CHECK(r.rows() > 10);
  CHECK(r.col(LogGroup::t)[1] == doctest::Approx(0.004));
  CHECK(r.col(LogGroup::A, 1, 0) == r.col("A10"));
  // The units summary.json recorded make the columns' units.
  for (const auto& col : r.log.columns(r.units()))
    if (col.group == LogGroup::err) CHECK(col.unit == "px");
  CHECK_THROWS_WITH_AS(r.col(LogGroup::err, 5), doctest::Contains("has no column err[5]"), Error);
}
