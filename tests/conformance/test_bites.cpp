// Proof that the conformance checks bite: each deliberately broken plugin in
// tests/plugins fails `softservo conformance` on exactly the check it was
// built to break — and on no unrelated check — while a sound plugin passes.
#include <doctest/doctest.h>
#include "../command_runner.hpp"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::string host_binary() { return std::string(SOFTSERVO_BINARY_DIR) + "/bin/softservo"; }

using softservo::testing::CommandResult;
using softservo::testing::run_command;

struct Outcome {
  int exit_code = -1;
  std::set<std::string> failed;  // "component check"
  std::set<std::string> passes;  // "component check"
  std::set<std::string> skips;   // "component check"
  int passed = 0;
  std::string output;
};

// Runs conformance on a test plugin (with `extra` arguments); collects the
// FAIL lines' checks.
Outcome conformance(const std::string& plugin, const std::string& extra = "") {
  const auto r =
      run_command(host_binary() + " conformance " + SOFTSERVO_TEST_PLUGIN_DIR + "/" + plugin + ".so" + extra);
  Outcome o;
  o.exit_code = r.exit_code;
  o.output = r.output;
  std::istringstream in(r.output);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string verdict, component, check;
    words >> verdict >> component >> check;
    if (verdict == "FAIL") o.failed.insert(component + " " + check);
    if (verdict == "PASS") {
      ++o.passed;
      o.passes.insert(component + " " + check);
    }
    if (verdict == "SKIP") o.skips.insert(component + " " + check);
  }
  return o;
}

// The FAIL lines of a run, whole.
std::vector<std::string> fail_lines(const Outcome& o) {
  std::vector<std::string> out;
  std::istringstream in(o.output);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("FAIL", 0) == 0) out.push_back(line);
  return out;
}

bool has_summary(const Outcome& o) {
  return o.output.find(" passed, ") != std::string::npos && o.output.find(" failed, ") != std::string::npos;
}

// Fails on exactly `expected`; `says` must appear in the output (the FAIL
// line saying what happened).
Outcome expect_fails_only(const std::string& plugin, const Outcome& o, const std::set<std::string>& expected,
                          const std::vector<std::string>& says = {}) {
  INFO(plugin << " output:\n" << o.output);
  CHECK(o.exit_code == 1);
  CHECK(o.failed == expected);
  CHECK(has_summary(o));
  for (const auto& text : says) CHECK_MESSAGE(o.output.find(text) != std::string::npos, "missing: " << text);
  return o;
}

Outcome expect_fails_only(const std::string& plugin, const std::set<std::string>& expected,
                          const std::vector<std::string>& says = {}) {
  return expect_fails_only(plugin, conformance(plugin), expected, says);
}

}  // namespace

TEST_CASE("a sound plugin passes conformance") {
  const Outcome o = conformance("good_plugin");
  INFO(o.output);
  CHECK(o.exit_code == 0);
  CHECK(o.failed.empty());
  CHECK(o.passed >= 8);
}

TEST_CASE("a feature with a wrong Jacobian fails on jacobian only") {
  expect_fails_only("wrong_jacobian_plugin", {"broken_jacobian jacobian"});
}

// Wrong at every shape: the square check and its m > n twin.
TEST_CASE("an estimator that diverges fails on converges and tall-converges only") {
  expect_fails_only("diverging_estimator_plugin", {"broken_diverging converges", "broken_diverging tall-converges"});
}

TEST_CASE("a controller that ignores its limit fails on velocity-limit and tall-velocity-limit only") {
  expect_fails_only("unlimited_controller_plugin",
                    {"broken_unlimited velocity-limit", "broken_unlimited tall-velocity-limit"});
}

TEST_CASE("laws right at m = n and wrong at m > n each fail their own tall check only") {
  expect_fails_only("tall_law_bites_plugin",
                    {"broken_tall_slow tall-converges", "broken_tall_energy tall-passive",
                     "broken_tall_unlimited tall-velocity-limit", "broken_tall_normal tall-near-singular"},
                    {"non-finite output for rank-deficient"});
}

TEST_CASE("estimators right at m = n and wrong at m > n each fail their own tall check only") {
  expect_fails_only(
      "tall_estimator_bites_plugin",
      {"broken_tall_stuck tall-converges", "broken_tall_unguarded tall-finite", "broken_tall_explorer tall-exploring"},
      {"wrote past u's n entries"});
}

TEST_CASE("a robot that ignores stop fails on stop only") {
  expect_fails_only("unstoppable_robot_plugin", {"broken_unstoppable stop"});
}

TEST_CASE("a robot that leaves the workspace it declares fails on workspace only") {
  expect_fails_only("escaping_robot_plugin", {"broken_escaping workspace"});
}

TEST_CASE("a descriptor with a missing field fails on descriptor, and nothing is loaded") {
  const Outcome o = conformance("incomplete_descriptor_plugin");
  INFO(o.output);
  CHECK(o.exit_code == 1);
  CHECK(o.failed == std::set<std::string>{"incomplete_descriptor_plugin.so descriptor"});
  CHECK(o.output.find("sdk_version is empty") != std::string::npos);
  CHECK(o.passed == 0);
}

TEST_CASE("a component of a kind the host does not know fails the library's load; the others are checked") {
  const Outcome o = conformance("unknown_kind_plugin");
  INFO(o.output);
  CHECK(o.exit_code == 1);
  CHECK(o.failed == std::set<std::string>{"unknown_kind_plugin.so load"});
  CHECK(o.output.find("component 'test_unknown_kind' is of kind 99, which this host does not know") !=
        std::string::npos);
  CHECK(o.passes.count("test_known_kind metadata") == 1);
}

TEST_CASE("incomplete metadata fails on metadata and parameters only") {
  expect_fails_only("incomplete_metadata_plugin", {"broken_metadata metadata", "broken_metadata parameters"});
}

// The defects a first kit missed: each caught by its own check.

TEST_CASE("a Jacobian right only at the smallest n fails on jacobian only") {
  expect_fails_only("wrong_jacobian_n3_plugin", {"broken_centroid_n jacobian"}, {"worst at n = 64"});
}

TEST_CASE("a Jacobian right up to 8 points, wrong on outlines of more, fails on jacobian only") {
  expect_fails_only("wrong_jacobian_many_points_plugin", {"broken_fourier_table jacobian"}, {"(n = 7, 8, 13, 32, 64;"});
}

TEST_CASE("a Jacobian wrong only for a non-default choice fails on jacobian only") {
  expect_fails_only("wrong_jacobian_param_plugin", {"broken_mode jacobian"}, {"worst at n = 2, mode = \"sum\""});
}

TEST_CASE("NaN on an isotropic point set fails on finite only") {
  expect_fails_only("nan_isotropic_plugin", {"broken_principal_axis finite"},
                    {"isotropic (regular 4-gon) at n = 4, defaults: η[0] = nan"});
}

TEST_CASE("an angle declared period 2π but returned in degrees fails on angles only") {
  expect_fails_only("degree_angle_plugin", {"broken_degree_angle angles"},
                    {"declared an angle of period 2π: outside (−π, π]"});
}

TEST_CASE("the shipped features that declare angles pass angles") {
  // angle (atan2 variant: 2π) and moments (orientation: π) declare angle
  // coordinates; each must pass the check, not skip it.
  for (const char* name : {"angle", "moments"}) {
    const auto r = run_command(host_binary() + " conformance " + name);
    INFO(name << " output:\n" << r.output);
    std::istringstream in(r.output);
    bool passed = false;
    for (std::string line; std::getline(in, line);) {
      std::istringstream words(line);
      std::string verdict, component, check;
      words >> verdict >> component >> check;
      passed = passed || (verdict == "PASS" && component == name && check == "angles");
    }
    CHECK(passed);
  }
}

TEST_CASE("a kink left unflagged at coincident points fails on degenerate only") {
  expect_fails_only("unflagged_kink_plugin", {"broken_kink degenerate"}, {"has a kink there"});
}

TEST_CASE("an allocation inside eval fails on no-alloc only") {
  // A sanitizer owns malloc: there the kit cannot count and says so with a
  // SKIP of no-alloc (docs/realtime-and-safety.md), so there is nothing to catch.
  const Outcome probe = conformance("allocating_feature_plugin");
  if (probe.output.find("SKIP  broken_allocating  no-alloc") != std::string::npos) {
    MESSAGE("no-alloc cannot count allocations in this build (sanitizer): nothing to catch");
    CHECK(probe.exit_code == 0);
    return;
  }
  expect_fails_only("allocating_feature_plugin", probe, {"broken_allocating no-alloc"}, {"allocations ("});
}

TEST_CASE("a camera whose heap grows with every grab fails on heap-steady only") {
  const Outcome probe = conformance("leaky_camera_plugin");
  if (probe.output.find("SKIP  broken_leaky  heap-steady") != std::string::npos) {
    MESSAGE("heap-steady cannot count allocations in this build (sanitizer): nothing to catch");
    CHECK(probe.exit_code == 0);
    return;
  }
  expect_fails_only("leaky_camera_plugin", probe, {"broken_leaky heap-steady"}, {"the heap grows"});
}

TEST_CASE("deferred cameras: unfinished pixels, or an index that comes with them, fail on deferred-pixels only") {
  const Outcome o = conformance("deferred_camera_plugin");
  expect_fails_only("deferred_camera_plugin", o,
                    {"broken_unfinished deferred-pixels", "broken_late_index deferred-pixels"},
                    {"after finish_pixels() its pixels differ", "index and time must be final at grab()"});
  CHECK(o.passes.count("deferred_sound deferred-pixels") == 1);
  CHECK(o.passes.count("deferred_sound frames") == 1);
  CHECK(o.passes.count("broken_unfinished frames") == 1);  // without deferring, a sound camera
}

TEST_CASE("a feature that keeps memory per construction fails on leaks only") {
  const Outcome probe = conformance("leaky_feature_plugin");
  if (probe.skips.count("broken_leaky_feature leaks")) {
    MESSAGE("leaks cannot count allocations in this build (sanitizer): nothing to catch");
    CHECK(probe.exit_code == 0);
    return;
  }
  expect_fails_only("leaky_feature_plugin", probe, {"broken_leaky_feature leaks"}, {"heap growth per construct"});
}

TEST_CASE("an observer that builds a message on the heap every cycle fails on no-alloc only") {
  const Outcome probe = conformance("allocating_observer_plugin");
  if (probe.skips.count("broken_allocating_observer no-alloc")) {
    MESSAGE("no-alloc cannot count allocations in this build (sanitizer): nothing to catch");
    CHECK(probe.exit_code == 0);
    return;
  }
  expect_fails_only("allocating_observer_plugin", probe, {"broken_allocating_observer no-alloc"},
                    {"allocations (", "on_cycle calls after 16 warm-up cycles"});
  // The observer's other checks ran and passed: the kit drives the new kind.
  for (const char* passing : {"broken_allocating_observer run", "broken_allocating_observer leaks"})
    CHECK_MESSAGE(probe.passes.count(passing), passing);
  CHECK(probe.skips.count("broken_allocating_observer images"));  // it wants neither frame nor overlay
}

TEST_CASE("an estimator poisoned for good by one NaN fails on recovers only") {
  expect_fails_only("poisoned_estimator_plugin", {"broken_poisoned recovers"}, {"never converged again"});
}

TEST_CASE("an exploring() that never ends fails on exploring-ends only") {
  expect_fails_only("endless_exploring_plugin", {"broken_endless exploring-ends"}, {"still true after 60 s"});
}

TEST_CASE("exceptions and aborts in eval are FAIL lines of the checks that met them; the rest still run") {
  // Both throw / abort only at coincident points: the checks that feed those
  // fail, naming the exception or the signal; the others pass.
  const std::set<std::string> met{"finite", "degenerate", "no-alloc"};
  std::set<std::string> expected;
  for (const char* c : {"broken_throwing", "broken_aborting"})
    for (const auto& check : met) expected.insert(std::string(c) + " " + check);
  const Outcome o = expect_fails_only("throwing_feature_plugin", expected);
  int threw = 0, aborted = 0;
  for (const auto& line : fail_lines(o)) {
    INFO(line);
    const bool throwing = line.find("broken_throwing") != std::string::npos;
    CHECK(line.find(throwing ? "plugin code threw std::runtime_error: coincident points"
                             : "plugin code crashed: killed by signal SIGABRT") != std::string::npos);
    (throwing ? threw : aborted)++;
  }
  CHECK(threw == 3);
  CHECK(aborted == 3);
  for (const char* passing : {"dimension", "jacobian", "deterministic"})
    CHECK(o.passes.count(std::string("broken_throwing ") + passing) == 1);
  // leaks counts at the C allocator; a sanitized build cannot, and skips it.
  CHECK(o.passes.count("broken_throwing leaks") + o.skips.count("broken_throwing leaks") == 1);
  CHECK(o.output.find("conformance: ") != std::string::npos);
}

// The reference fake peer, on a UNIX socket in the directory the kit gives
// each robot check, reporting what it receives.
const std::string kPeer = std::string(" --peer '") + SOFTSERVO_BINARY_DIR +
                          "/bin/softservo-robot-server --socket {dir}/robot.sock --report --max-velocity 1'";

TEST_CASE("robot drivers against the reference peer: each defect fails exactly its own check, a sound one passes") {
  const Outcome o = conformance("peer_robot_plugin", kPeer);
  expect_fails_only("peer_robot_plugin", o,
                    {"broken_no_timeout peer-timeout", "broken_stale stale-state", "broken_unfollowing follows",
                     "broken_deaf_start start-interrupt", "broken_chatty quiet-after-stop"},
                    {"a call had not returned after", "its state reported as fresh", "moved 0 along it",
                     "after the stop request", "after it"});
  for (const char* check : {"dof", "velocity-limit", "stop", "non-finite", "peer-timeout", "stale-state", "follows",
                            "start-interrupt", "quiet-after-stop"})
    CHECK_MESSAGE(o.passes.count(std::string("peer_sound ") + check), check);
}

TEST_CASE("without a peer, a peer driver's checks are skipped and the verdict is UNTESTED, exit 3") {
  // Without a peer every start() fails; a short connect window keeps the
  // 6 drivers x 7 start()s from waiting 2 s each.
  const Outcome o = conformance("peer_robot_plugin", " --set connect_timeout=0.05");
  INFO(o.output);
  CHECK(o.exit_code == 3);
  CHECK(o.failed.empty());
  CHECK(o.output.find("UNTESTED  peer_sound") != std::string::npos);
  CHECK(o.output.find("6 untested") != std::string::npos);
  CHECK(o.skips.count("peer_sound peer-timeout"));
  CHECK(o.output.find("--peer") != std::string::npos);  // the SKIP says how to give one
  // --untested-ok: shown, not counted.
  const auto ok = run_command(
      host_binary() + " conformance " + SOFTSERVO_TEST_PLUGIN_DIR +
      "/peer_robot_plugin.so --set connect_timeout=0.05 --untested-ok peer_sound --untested-ok broken_no_timeout "
      "--untested-ok broken_stale --untested-ok broken_unfollowing --untested-ok "
      "broken_deaf_start --untested-ok broken_chatty");
  CHECK(ok.exit_code == 0);
  CHECK(ok.output.find("(expected: --untested-ok)") != std::string::npos);
}

TEST_CASE("a peer that does not start is a SKIP with the reason; a bad --peer is a usage error") {
  const Outcome missing = conformance("peer_robot_plugin", " --peer 'no-such-peer-program --x'");
  INFO(missing.output);
  CHECK(missing.exit_code == 3);
  CHECK(missing.output.find("the peer does not start") != std::string::npos);
  const auto unclosed = run_command(host_binary() + " conformance " + SOFTSERVO_TEST_PLUGIN_DIR +
                                    "/peer_robot_plugin.so --peer \"softservo-robot-server '--socket\"");
  CHECK(unclosed.exit_code == 2);
  CHECK(unclosed.output.find("error: --peer: unclosed") != std::string::npos);
}

TEST_CASE("a controller timed by the wall clock fails on deterministic only") {
  expect_fails_only("wall_clock_controller_plugin", {"broken_wall_clock deterministic"},
                    {"the same inputs gave another output"});
}

TEST_CASE("a controller that rescales u without the final clamp fails on velocity-limit only") {
  expect_fails_only("unclamped_controller_plugin", {"broken_unclamped velocity-limit"}, {"1 ulp over"});
}

TEST_CASE("an observer that blocks 50 ms in on_cycle fails on time-budget only") {
  expect_fails_only("slow_observer_plugin", {"broken_slow_observer time-budget"}, {"median 5"});
}

TEST_CASE("--list prints every check of every kind with what it proves, and every check a run reports") {
  const auto r = run_command(host_binary() + " conformance --list");
  INFO(r.output);
  CHECK(r.exit_code == 0);
  std::set<std::string> listed;
  std::istringstream in(r.output);
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string kind, check;
    words >> kind >> check;
    listed.insert(check);
  }
  for (const char* check : {"jacobian", "degenerate", "no-alloc", "recovers", "exploring-ends", "bounded-noise",
                            "timestamps", "deterministic", "time-budget", "peer-timeout", "stale-state", "follows",
                            "start-interrupt", "quiet-after-stop"})
    CHECK_MESSAGE(listed.count(check), check);
  // Every check name a run prints is one --list knows (a check that reports
  // a second name, as camera frames does with timestamps, lists it).
  for (const char* plugin : {"good_plugin", "deferred_camera_plugin", "allocating_observer_plugin",
                             "unlimited_controller_plugin", "diverging_estimator_plugin", "wrong_jacobian_plugin"}) {
    const Outcome o = conformance(plugin);
    for (const auto* set : {&o.passes, &o.failed, &o.skips})
      for (const auto& entry : *set) {
        const std::string check = entry.substr(entry.find(' ') + 1);
        CHECK_MESSAGE(listed.count(check), std::string(plugin) << ": " << check);
      }
  }
}

TEST_CASE("--set and --points check the author's own configuration") {
  const std::string lib = std::string(SOFTSERVO_TEST_PLUGIN_DIR) + "/wrong_jacobian_param_plugin.so";
  // The default choice alone passes; the broken one alone fails.
  const auto good = run_command(host_binary() + " conformance " + lib + " --set mode=difference");
  INFO(good.output);
  CHECK(good.exit_code == 0);
  CHECK(good.output.find("the --set values") != std::string::npos);
  const auto bad = run_command(host_binary() + " conformance " + lib + " --set mode=sum");
  CHECK(bad.exit_code == 1);
  // --points: the centroid is right at n = 2 and wrong at n = 3.
  const std::string centroid = std::string(SOFTSERVO_TEST_PLUGIN_DIR) + "/wrong_jacobian_n3_plugin.so";
  CHECK(run_command(host_binary() + " conformance " + centroid + " --points 2").exit_code == 0);
  const auto three = run_command(host_binary() + " conformance " + centroid + " --points 3");
  CHECK(three.exit_code == 1);
  CHECK(three.output.find("worst at n = 3") != std::string::npos);
  // A bad --set is one error line, exit 2.
  const auto typo = run_command(host_binary() + " conformance " + lib + " --set mdoe=sum");
  CHECK(typo.exit_code == 2);
  CHECK(typo.output.find("error: --set mdoe=sum: no component under test declares 'mdoe'; did you mean 'mode'?") !=
        std::string::npos);
  const auto range = run_command(host_binary() + " conformance " + lib + " --set mode=product");
  CHECK(range.exit_code == 2);
  CHECK(range.output.find("error: --set mode=product:") != std::string::npos);
}

TEST_CASE("a missing target is a usage error, not a conformance result") {
  const auto r = run_command(host_binary() + " conformance /nonexistent/lib.so");
  CHECK(r.exit_code == 2);
  const auto n = run_command(host_binary() + " conformance no_such_component");
  CHECK(n.exit_code == 2);
}
