// Injected faults in the linear test world ([[faults]]): each gives its
// expected outcome, the log stays complete and no command exceeds the limit.
#include "run_support.hpp"

#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

using namespace softservo;
using namespace softservo::testing;
using softservo::host::FaultCause;
using softservo::host::StopKind;

namespace {

const char* kLinear = "configs/linear_point_2dof.toml";
constexpr double kLimit = 50.0;  // [safety] max_velocity of the linear config

void check_common(const RunOutcome& o) {
  const LogCheck c = check_log(o, 2);
  CHECK(c.complete);
  CHECK(c.all_finite_u);
  CHECK(c.max_abs_u <= kLimit * (1 + 1e-9));
  for (auto& r : o.robots) {
    CHECK(r->non_finite == 0);
    CHECK(r->max_abs <= kLimit * (1 + 1e-9));
    CHECK(r->stops >= 1);  // every run ends with the robots stopped
  }
  CHECK(o.result.robots_stopped);
}

}  // namespace

TEST_CASE("the unfaulted linear task converges (the reference for the faulted runs)") {
  auto o = run_config(kLinear, "", {}, "faults-reference");
  CHECK(o.result.converged);
  CHECK(o.result.faults_injected == 0);
  check_common(o);
  // The faults below happen at 0.5 s; the task must still be under way then.
  CHECK(*o.result.converge_time_s > 0.8);
}

TEST_CASE("hidden marker: the robots hold, then the task recovers and converges") {
  auto o = run_config(kLinear, "[[faults]]\ntype = \"hide_marker\"\nat = 0.5\ncycles = 50\npoints = [0]\n", {},
                      "faults-hide");
  CHECK(o.result.converged);
  CHECK(o.result.faults_injected == 1);
  check_common(o);
  const Log log = read_log(o.dir);
  const auto valid = log.column("valid0"), phase = log.column("phase"), u0 = log.column("u0"), u1 = log.column("u1");
  long hidden = 0;
  for (std::size_t i = 0; i < valid.size(); ++i)
    if (valid[i] == 0.0) {
      ++hidden;
      CHECK(phase[i] == 2.0);  // hold
      CHECK(u0[i] == 0.0);
      CHECK(u1[i] == 0.0);
    }
  CHECK(hidden == 50);
}

TEST_CASE("hidden marker for good: a fault stop once max_invalid_time has passed") {
  auto o = run_config(kLinear, "[[faults]]\ntype = \"hide_marker\"\nat = 0.5\ncycles = -1\n",
                      {"safety.max_invalid_time=0.3"}, "faults-hide-forever");
  CHECK_FALSE(o.result.converged);
  CHECK(o.result.stop.cause == FaultCause::PointsInvalid);
  CHECK(o.result.stop.message.find("(points 0)") != std::string::npos);
  CHECK(o.result.time_s == doctest::Approx(0.5 + 0.3).epsilon(0.02));
  check_common(o);
}

TEST_CASE("camera roll step of 20 degrees mid-run: Broyden re-adapts and the task converges") {
  auto o = run_config(kLinear, "[[faults]]\ntype = \"camera_roll\"\nat = 0.5\nvalue = 20.0\ncenter = [320.0, 240.0]\n",
                      {}, "faults-roll");
  CHECK(o.result.converged);
  check_common(o);
  // The image point jumps at the step, so the error does too.
  const Log log = read_log(o.dir);
  const auto t = log.column("t"), e0 = log.column("err0");
  std::size_t step = 0;
  while (step < t.size() && t[step] + 1e-9 < 0.5) ++step;
  REQUIRE(step + 1 < t.size());
  CHECK(std::abs(e0[step] - e0[step - 1]) > 5.0);
}

TEST_CASE("dropped frames: the measurement is held, the task still converges") {
  auto o = run_config(kLinear, "[[faults]]\ntype = \"drop_frames\"\nat = 0.5\ncycles = 25\n", {}, "faults-drop");
  CHECK(o.result.converged);
  check_common(o);
}

TEST_CASE("a NaN in any signal stops the run; no non-finite command reaches a robot") {
  for (const char* signal : {"x", "s", "eta", "A", "u"}) {
    CAPTURE(signal);
    auto o = run_config(kLinear, std::string("[[faults]]\ntype = \"nan\"\nat = 0.5\nsignal = \"") + signal + "\"\n", {},
                        std::string("faults-nan-") + signal);
    CHECK_FALSE(o.result.converged);
    CHECK(o.result.stop.cause == FaultCause::NonFinite);
    CHECK(o.result.stop.message.rfind(std::string("non-finite ") + signal + ",", 0) == 0);
    CHECK(o.result.time_s == doctest::Approx(0.5));
    check_common(o);
    nlohmann::json summary = nlohmann::json::parse(std::ifstream(o.dir + "/summary.json"));
    CHECK(summary["stop_reason"] == o.result.stop.text());
  }
}

TEST_CASE("a stiffness fault needs a world that can change it") {
  CHECK_THROWS_WITH_AS(run_config(kLinear, "[[faults]]\ntype = \"stiffness\"\nvalue = 2.0\n", {}, "faults-stiffness"),
                       doctest::Contains("can change its stiffness"), softservo::Error);
}

TEST_CASE("fault tables are validated like every other table") {
  auto reg = registry();
  const std::string path = source_path(kLinear);
  auto resolve = [&](const std::string& extra) {
    return host::ConfigDocument::parse(read_text(path) + "\n" + extra, path).resolve(*reg);
  };
  CHECK_THROWS_WITH(resolve("[[faults]]\ntype = \"meteor\"\n"), doctest::Contains("one of"));
  CHECK_THROWS_WITH(resolve("[[faults]]\ntype = \"nan\"\nsignl = \"x\"\n"), doctest::Contains("did you mean 'signal'"));
  CHECK_THROWS_WITH(resolve("[[faults]]\ntype = \"stiffness\"\nvalue = -1.0\n"), doctest::Contains("factor"));
  CHECK(resolve("[[faults]]\ntype = \"nan\"\nsignal = \"A\"\nat = 2.0\n").faults.at(0).signal == "A");
}

TEST_CASE("acceleration limit: the command ramps, |Δu| <= a·δt over the whole log") {
  auto o = run_config(kLinear, "", {"safety.max_acceleration=200.0"}, "safety-accel");
  CHECK(o.result.converged);
  check_common(o);
  const Log log = read_log(o.dir);
  for (const char* c : {"u0", "u1"}) {
    const auto u = log.column(c);
    double worst = std::abs(u.front());
    for (std::size_t i = 1; i < u.size(); ++i) worst = std::max(worst, std::abs(u[i] - u[i - 1]));
    CHECK(worst <= 200.0 * 0.004 * (1 + 1e-9) + 1e-12);
  }
}

TEST_CASE("task-space box: a command that would leave it stops the run before it is sent") {
  auto o = run_config(kLinear, "", {"safety.box_min=-1.0", "safety.box_max=1.0"}, "safety-box");
  CHECK_FALSE(o.result.converged);
  CHECK(o.result.stop.cause == FaultCause::Box);
  CHECK(o.result.stop.message.rfind("task-space box, x", 0) == 0);
  check_common(o);
  const Log log = read_log(o.dir);
  for (const char* c : {"x0", "x1"})
    for (double x : log.column(c)) CHECK(std::abs(x) <= 1.0);
}

TEST_CASE("simulated sponge: 50 hidden-marker cycles then a 20 degree camera roll step, still converges") {
  auto reg = registry();
  if (!reg->find("sim.elastic")) {
    MESSAGE("sim.elastic not built: skipped");
    return;
  }
  auto o = run_config("configs/sim_point_2dof.toml",
                      "[[faults]]\ntype = \"hide_marker\"\nat = 1.0\ncycles = 50\npoints = [0, 1, 2, 3, 4]\n"
                      "[[faults]]\ntype = \"camera_roll\"\nat = 2.0\nvalue = 20.0\n",
                      {}, "faults-sim-hide-roll");
  CHECK(o.result.converged);
  CHECK(o.result.faults_injected == 2);
  const Log log = read_log(o.dir);
  CHECK((log.parse_ok && static_cast<long>(log.rows.size()) == o.result.cycles));
  long hold = 0;
  for (double ph : log.column("phase")) hold += ph == 2.0;
  CHECK(hold == 50);
  for (auto& r : o.robots) {
    CHECK(r->non_finite == 0);
    CHECK(r->max_abs <= r->max_velocity());
  }
}
