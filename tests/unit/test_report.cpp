// `softservo report` on a point task, an angle task, a curvature task and a
// task that mixes px and rad: every axis of every gnuplot script carries the
// unit of what it shows, the equal-aspect image-plane plot is drawn only for
// px-px coordinates, and the tables give speeds in the robots' units.
#include "config/document.hpp"
#include "report/report.hpp"
#include "report/run_data.hpp"
#include "run/loop.hpp"
#include "test_support.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

using namespace softservo;
using namespace softservo::host;

namespace {

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const char* kCommon = R"(
[estimator]
plugin  = "broyden"
gain    = 0.01
initial = "identity"

[controller]
plugin   = "robust_passivity"
damping  = 5.0
iss_gain = 0.01
slope    = 3.0
limit    = 0.5
)";

// Runs `toml` (a task in the linear world, virtual time) into test-runs/NAME.
std::string run(const std::string& name, const std::string& toml) {
  const std::string dir = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/report-" + name;
  std::filesystem::remove_all(dir);
  auto reg = softservo::testing::build_registry();
  const auto cfg = ConfigDocument::parse(toml + kCommon, name + ".toml", {}).resolve(*reg);
  auto p = Pipeline::build(cfg, *reg);
  RunOptions opt;
  opt.out_dir = dir;
  opt.quiet = true;
  run_pipeline(p, cfg, opt);
  return dir;
}

// The point task of configs/linear_point_2dof.toml, shortened.
std::string point_run() {
  const std::string dir = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/report-point";
  std::filesystem::remove_all(dir);
  auto reg = softservo::testing::build_registry();
  const auto cfg = ConfigDocument::load(softservo::testing::source_path("configs/linear_point_2dof.toml"),
                                        {"task.duration=4", "task.name=\"point\""})
                       .resolve(*reg);
  auto p = Pipeline::build(cfg, *reg);
  RunOptions opt;
  opt.out_dir = dir;
  opt.quiet = true;
  run_pipeline(p, cfg, opt);
  return dir;
}

// An angle task: the second point moves in v with x, turning the line 0 → 1.
std::string angle_run() {
  return run("angle", R"(
[task]
name = "angle"
duration = 3.0
tolerance = [0.001]
[tracker]
plugin = "linear"
points = [[300.0, 200.0], [350.0, 200.0]]
B      = [[0.0], [0.0], [0.0], [10.0]]
[[features]]
plugin  = "angle"
points  = [1, 0]            # the line from point 1 to point 0: 0 rad at the start
variant = "atan2"
target  = [0.2]
[[robots]]
plugin = "mock"
dof    = 1
)");
}

// A curvature task: the middle of three points moves in v.
std::string curvature_run() {
  return run("curvature", R"(
[task]
name = "curvature"
duration = 3.0
tolerance = [0.001]
[tracker]
plugin = "linear"
points = [[300.0, 200.0], [340.0, 190.0], [380.0, 200.0]]
B      = [[0.0], [0.0], [0.0], [-10.0], [0.0], [0.0]]
[[features]]
plugin = "curvature"
points = [0, 1, 2]
target = [0.55]
[[robots]]
plugin = "mock"
dof    = 1
)");
}

// Mixed units: η = (θ rad, μ px, ν px), the angle first.
std::string mixed_run() {
  return run("mixed", R"(
[task]
name = "mixed"
duration = 3.0
tolerance = [0.001, 1.0, 1.0]
[tracker]
plugin = "linear"
points = [[300.0, 200.0], [350.0, 200.0]]
B      = [[2.0, 0.3, 0.0], [-0.4, 1.5, 0.0], [2.0, 0.3, 0.0], [-0.4, 1.5, 10.0]]
[[features]]
plugin  = "angle"
points  = [1, 0]            # the line from point 1 to point 0: 0 rad at the start
variant = "atan2"
target  = [0.2]
[[features]]
plugin = "point"
points = [0]
target = [310.0, 210.0]
[[robots]]
plugin = "mock"
dof    = 3
)");
}

bool has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

}  // namespace

TEST_CASE("report: a point task is drawn in the image plane at equal aspect, in px") {
  const std::string dir = point_run();
  const RunData r = load_run(dir);
  CHECK(r.eta_units == std::vector<std::string>{"px", "px"});  // from Feature::unit(), via summary.json
  CHECK(r.eta_kinds == std::vector<std::string>{"point", "point"});
  const std::string out = dir + "/report";
  write_report({dir}, out);
  const std::string traj = read(out + "/error_trajectory.gp");
  CHECK(has(traj, "set xlabel 'Δμ (px)'"));
  CHECK(has(traj, "set ylabel 'Δν (px)'"));
  CHECK(has(traj, "set size ratio -1"));
  const std::string err = read(out + "/point_errors.gp");
  CHECK(has(err, "set ylabel '|Δη_{1} point (px)|'"));
  CHECK(has(err, "set ylabel '|Δη_{2} point (px)|'"));
  CHECK(has(err, "set xlabel 'time (s)'"));
  CHECK(has(err, "1 with lines dt 3"));  // the tolerance, 1 px
  const std::string flow = read(out + "/point_flow.gp");
  CHECK(has(flow, "set ylabel 'dη_{1}/dt (px/s)'"));
  CHECK(has(flow, "set ylabel 'dη_{2}/dt (px/s)'"));
  // The mock robot declares no unit: said so, not a bare "/s".
  const std::string md = read(out + "/report.md");
  CHECK(has(md, "x units/s"));
  CHECK(!has(md, "| 0 /s"));
  CHECK(!std::filesystem::exists(out + "/point_normalised.png"));
}

TEST_CASE("report: an angle task is labelled in rad, normalised, and kept out of the image-plane plot") {
  const std::string dir = angle_run();
  const std::string out = dir + "/report";
  write_report({dir}, out);
  CHECK(!std::filesystem::exists(out + "/error_trajectory.gp"));
  const std::string err = read(out + "/angle_errors.gp");
  CHECK(has(err, "set ylabel '|Δη_{1} angle (rad)|'"));
  CHECK(has(err, "0.001 with lines dt 3"));
  CHECK(has(read(out + "/angle_flow.gp"), "set ylabel 'dη_{1}/dt (rad/s)'"));
  const std::string norm = read(out + "/angle_normalised.gp");
  CHECK(has(norm, "set ylabel 'Δη_i(t) / |Δη_i(0)|'"));
  CHECK(has(norm, "Δη_{1} angle (rad), |Δη_{1}(0)| = 0.2"));  // 0.2 rad from the target at the start
  CHECK(has(read(out + "/report.md"), "rad |"));              // final error in rad, to 4 decimals
}

TEST_CASE("report: a curvature task is dimensionless, its flow in 1/s") {
  const std::string dir = curvature_run();
  const std::string out = dir + "/report";
  write_report({dir}, out);
  CHECK(has(read(out + "/curvature_errors.gp"), "set ylabel '|Δη_{1} curvature (dimensionless)|'"));
  CHECK(has(read(out + "/curvature_flow.gp"), "set ylabel 'dη_{1}/dt (1/s)'"));
  CHECK(has(read(out + "/curvature_normalised.gp"), "Δη_{1} curvature (dimensionless), |Δη_{1}(0)|"));
}

TEST_CASE("report: mixed rad and px, every coordinate in its own unit; speeds per axis in the robots' units") {
  const std::string dir = mixed_run();
  // What a robot with declared units (sim.arm m, sim.rotary rad) records.
  nlohmann::json s = nlohmann::json::parse(std::ifstream(dir + "/summary.json"));
  CHECK(s["eta_units"] == nlohmann::json({"rad", "px", "px"}));
  CHECK(s["x_units"] == nlohmann::json({"", "", ""}));
  s["x_units"] = {"m", "m", "rad"};
  std::ofstream(dir + "/summary.json") << s.dump(2);
  const std::string out = dir + "/report";
  write_report({dir}, out);
  // (θ, μ) is not an image-plane pair: no equal-aspect sliver.
  CHECK(!std::filesystem::exists(out + "/error_trajectory.gp"));
  const std::string err = read(out + "/mixed_errors.gp");
  CHECK(has(err, "set ylabel '|Δη_{1} angle (rad)|'"));
  CHECK(has(err, "set ylabel '|Δη_{2} point (px)|'"));
  CHECK(has(err, "set ylabel '|Δη_{3} point (px)|'"));
  const std::string flow = read(out + "/mixed_flow.gp");
  CHECK(has(flow, "set ylabel 'dη_{1}/dt (rad/s)'"));
  CHECK(has(flow, "set ylabel 'dη_{3}/dt (px/s)'"));
  const std::string md = read(out + "/report.md");
  CHECK(has(md, "m/s, "));
  CHECK(has(md, " rad/s |"));
  CHECK(has(md, "] rad  ["));  // final error grouped by unit
  CHECK(has(md, "] px |"));
}

TEST_CASE("report: many runs of several tasks give one trajectory panel per task") {
  std::vector<std::string> dirs;
  for (int i = 0; i < 7; ++i) {
    const std::string dir = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/report-many-" + std::to_string(i);
    std::filesystem::remove_all(dir);
    auto reg = softservo::testing::build_registry();
    const auto cfg = ConfigDocument::load(softservo::testing::source_path("configs/linear_point_2dof.toml"),
                                          {"task.duration=1", std::string("task.name=\"task-") + "aaabbcc"[i] + "\""})
                         .resolve(*reg);
    auto p = Pipeline::build(cfg, *reg);
    RunOptions opt;
    opt.out_dir = dir;
    opt.quiet = true;
    run_pipeline(p, cfg, opt);
    dirs.push_back(dir);
  }
  const std::string out = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/report-many";
  std::filesystem::remove_all(out);
  write_report(dirs, out);
  const std::string traj = read(out + "/error_trajectory.gp");
  CHECK(has(traj, "set multiplot layout 2,2"));  // 3 tasks: a 2 x 2 grid
  CHECK(has(traj, "set title 'task-a'"));
  CHECK(has(traj, "set title 'task-c'"));
  CHECK(has(traj, "set xlabel 'Δμ (px)'"));
}

TEST_CASE("report: an output directory named with a quote, a space, a $ and a ; gets its figures") {
  // gnuplot is started without a shell and every path in its scripts is
  // quoted for gnuplot: no character of a directory name is special.
  const std::string dir = point_run();
  const std::string out = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/report it's \"quoted\" $HOME; x";
  std::filesystem::remove_all(out);
  write_report({dir}, out);
  for (const char* png : {"error_trajectory.png", "point_errors.png", "point_flow.png"}) {
    CAPTURE(png);
    REQUIRE(std::filesystem::exists(out + "/" + png));
    CHECK(std::filesystem::file_size(out + "/" + png) > 1000);
  }
  CHECK(has(read(out + "/point_errors.gp"), "report it''s \"quoted\" $HOME; x/point_errors.png"));
}

TEST_CASE("report: a log killed mid-line, with CRLF, quoted names or a header only reads as far as it is whole") {
  const std::string dir = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/report-hand-made";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  auto log = [&](const std::string& text) { std::ofstream(dir + "/log.csv", std::ios::binary) << text; };
  auto error_of = [&]() {
    try {
      load_run(dir);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // CRLF, an extra whose name holds a comma (quoted), and a last line the kill cut.
  log("t,phase,x0,err0,\"robots[0].a,b\"\r\n0,1,0.5,2,7\r\n0.004,1,0.6,1.5,8\r\n0.008,1,0.");
  RunData r = load_run(dir);
  CHECK(r.rows() == 2);
  CHECK(r.col(LogGroup::x, 0) == std::vector<double>{0.5, 0.6});
  CHECK(r.col(LogGroup::err, 0).back() == 1.5);
  CHECK(r.col("robots[0].a,b") == std::vector<double>{7, 8});
  CHECK(r.log.shape().extras == std::vector<std::string>{"robots[0].a,b"});
  CHECK(r.size(LogGroup::A) == 0);  // an older or smaller log: the group is absent, not an error
  CHECK(!r.has(LogGroup::degenerate));

  log("t,x0,err0\n");  // a run stopped before its first cycle ended
  CHECK(load_run(dir).rows() == 0);
  CHECK_THROWS_WITH_AS(write_report({dir}, dir + "/report"), doctest::Contains("holds no cycle"), Error);

  log("t,x0,err0\n0,1,2\n0.004,abc,2\n");
  CHECK(has(error_of(), "/log.csv:3: not a number in column 'x0': 'abc'"));
  log("t,x0,err0\n0,1\n");
  CHECK(has(error_of(), "/log.csv:2: expected 3 values, found 2"));
  log("t,x0,x0\n0,1,1\n");
  CHECK(has(error_of(), "/log.csv:1: the column 'x0' appears twice"));
  log("");
  CHECK(has(error_of(), "log.csv is empty"));
  std::filesystem::remove(dir + "/log.csv");
  CHECK(has(error_of(), "(is " + dir + " a run directory?)"));
}
