// No run of a study commands more than its velocity limit or leaves its
// workspace box: a reader over each case's log.csv (|u_i| against
// [safety] max_velocity, x against box_min/box_max, as its config.toml
// states them) checks a study's outputs. The ctest runs a short study of the
// shape_robustness study's hardest cases (configs/studies/shape_robustness.toml:
// 2 px of noise, a camera rolled 90° and 170°, cut short) and reads every
// case; pointed at a whole study's output it reads every case there:
//
//   SOFTSERVO_STUDY_DIR=runs/shape_robustness build/bin/tests/sweep_tests --test-case='*study stays inside*'
#include "sweep_support.hpp"

#include <softservo/csv.hpp>

#include <doctest/doctest.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Limits {
  std::vector<double> vmax, lo, hi;  // n entries each; ±inf where not stated
};

// 1 or n entries, as the pipeline file allows; `fill` when absent.
std::vector<double> per_coordinate(const toml::table& safety, const char* key, int n, double fill) {
  std::vector<double> out(static_cast<std::size_t>(n), fill);
  const toml::array* a = safety[key].as_array();
  if (const auto v = safety[key].value<double>()) std::fill(out.begin(), out.end(), *v);
  if (!a) return out;
  for (int i = 0; i < n; ++i) {
    const auto& node = (*a)[a->size() == 1 ? 0 : static_cast<std::size_t>(i)];
    out[static_cast<std::size_t>(i)] = node.value<double>().value_or(fill);
  }
  return out;
}

// What one run broke: empty when every |u_i| ≤ vmax_i and every x_i inside
// [lo_i, hi_i] on every row of its log.
std::string violations(const std::vector<std::string>& header, const std::vector<std::vector<double>>& rows,
                       const Limits& lim) {
  std::ostringstream out;
  const int n = static_cast<int>(lim.vmax.size());
  auto col = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  double worst_u = 0.0, worst_x = 0.0;
  for (int i = 0; i < n; ++i) {
    const int ui = col("u" + std::to_string(i)), xi = col("x" + std::to_string(i)), t = col("t");
    if (ui < 0 || xi < 0) return "no column u" + std::to_string(i) + " or x" + std::to_string(i);
    for (const auto& r : rows) {
      const double u = std::abs(r[static_cast<std::size_t>(ui)]), x = r[static_cast<std::size_t>(xi)];
      const auto k = static_cast<std::size_t>(i);
      if (u > lim.vmax[k] && u - lim.vmax[k] > worst_u) {
        worst_u = u - lim.vmax[k];
        out << "t = " << r[static_cast<std::size_t>(t)] << ": |u" << i << "| = " << u << " > max_velocity "
            << lim.vmax[k] << "; ";
      }
      const double outside = std::max(lim.lo[k] - x, x - lim.hi[k]);
      if (outside > 0.0 && outside > worst_x) {
        worst_x = outside;
        out << "t = " << r[static_cast<std::size_t>(t)] << ": x" << i << " = " << x << " outside [" << lim.lo[k] << ", "
            << lim.hi[k] << "]; ";
      }
    }
  }
  return out.str();
}

struct RunRead {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  Limits limits;
  int n = 0;
};

RunRead read_run_dir(const fs::path& dir) {
  RunRead r;
  const toml::table cfg = toml::parse_file((dir / "config.toml").string());
  softservo::csv::Reader csv((dir / "log.csv").string());
  REQUIRE(csv.next());
  r.header = csv.strings();
  for (const auto& h : r.header)
    if (h.size() > 1 && h[0] == 'x' && std::all_of(h.begin() + 1, h.end(), [](char c) { return c >= '0' && c <= '9'; }))
      ++r.n;
  while (csv.next()) {
    std::vector<double> row;
    row.reserve(csv.size());
    for (const auto& f : csv.fields()) row.push_back(std::strtod(std::string(f).c_str(), nullptr));
    r.rows.push_back(std::move(row));
  }
  const toml::table empty;
  const toml::table& safety = cfg["safety"].as_table() ? *cfg["safety"].as_table() : empty;
  r.limits = {per_coordinate(safety, "max_velocity", r.n, kInf), per_coordinate(safety, "box_min", r.n, -kInf),
              per_coordinate(safety, "box_max", r.n, kInf)};
  return r;
}

// The largest |u_i| / max_velocity_i over the run (how close it came).
double peak_ratio(const RunRead& r) {
  double peak = 0.0;
  for (int i = 0; i < r.n; ++i) {
    const auto it = std::find(r.header.begin(), r.header.end(), "u" + std::to_string(i));
    if (it == r.header.end()) continue;
    const auto c = static_cast<std::size_t>(it - r.header.begin());
    for (const auto& row : r.rows) peak = std::max(peak, std::abs(row[c]) / r.limits.vmax[static_cast<std::size_t>(i)]);
  }
  return peak;
}

// Every case of a study's output directory: its name and what it broke.
int check_study(const fs::path& out) {
  int cases = 0;
  for (const auto& e : fs::directory_iterator(out / "cases")) {
    if (!fs::exists(e.path() / "log.csv")) continue;
    const RunRead r = read_run_dir(e.path());
    const std::string name = e.path().filename().string();
    CAPTURE(name);
    CHECK(r.rows.size() > 0);
    CHECK(r.limits.vmax.size() == static_cast<std::size_t>(r.n));
    const std::string what = violations(r.header, r.rows, r.limits);
    CHECK_MESSAGE(what.empty(), name << ": " << what);
    MESSAGE(name << ": peak |u_i| / max_velocity_i = " << peak_ratio(r));
    ++cases;
  }
  return cases;
}

}  // namespace

TEST_CASE("the limits reader finds a command above its limit and a position outside its box") {
  const std::vector<std::string> header{"t", "x0", "x1", "u0", "u1"};
  const Limits lim{{0.05, 0.05}, {0.0, 0.0}, {1.0, 1.0}};
  CHECK(violations(header, {{0.0, 0.5, 0.5, 0.05, -0.05}}, lim).empty());
  CHECK(violations(header, {{0.0, 0.5, 0.5, 0.0500001, 0.0}}, lim).find("|u0|") != std::string::npos);
  CHECK(violations(header, {{0.0, 0.5, 1.001, 0.0, 0.0}}, lim).find("x1 = ") != std::string::npos);
  CHECK(violations(header, {{0.0, -0.001, 0.5, 0.0, 0.0}}, lim).find("x0 = ") != std::string::npos);
}

TEST_CASE("a shape robustness study stays inside every velocity limit and workspace box") {
  if (const char* dir = std::getenv("SOFTSERVO_STUDY_DIR")) {
    const int n = check_study(dir);
    MESSAGE(n << " cases read in " << std::string(dir));  // (a char* would print as a pointer)
    CHECK(n > 0);
    return;
  }
  if (!fs::exists(fs::path(SOFTSERVO_PLUGIN_DIR) / "softservo_sim.so")) {
    MESSAGE("skipped: the simulator is not built");
    return;
  }
  const std::string shape = std::string(SOFTSERVO_SOURCE_DIR) + "/configs/shape/";
  // The study's hardest cases (its axes), cut short (20 s, the plate 12 s):
  // test motions and the first seconds of control, where a near-singular Â
  // drove fastest.
  const std::string study = sweeptest::write_study("study_limits", R"([study]
name = "study_limits"
timeout_s = 300

[[groups]]
name     = "beam_two_grippers"
pipeline = ")" + shape + R"(beam_two_grippers.toml"
set      = { "task.duration" = 20.0 }
axes     = { "world.camera.noise_px" = [2.0] }

[[groups]]
name     = "beam_two_grippers-roll"
pipeline = ")" + shape + R"(beam_two_grippers.toml"
set      = { "task.duration" = 20.0 }
[[groups.cases]]
"world.camera.roll_deg" = 170.0
"features[0].target"    = [3.045257]

[[groups]]
name     = "beam_s_bend"
pipeline = ")" + shape + R"(beam_s_bend.toml"
set      = { "task.duration" = 20.0 }
axes     = { "world.camera.noise_px" = [2.0] }

[[groups]]
name     = "plate_corner_lift"
pipeline = ")" + shape + R"(plate_corner_lift.toml"
set      = { "task.duration" = 12.0 }
axes     = { "world.camera.roll_deg" = [90.0] }
)");
  const std::string out = sweeptest::work_dir("study_limits") + "/out";
  const auto r =
      softservo::testing::run_command(sweeptest::host() + " sweep " + study + " --out " + out + " --jobs 2 --force");
  INFO(r.output);
  REQUIRE(fs::exists(fs::path(out) / "results.csv"));
  CHECK(check_study(out) == 4);
}
