// The log channel (softservo/log.hpp, log_router.hpp): a component's message
// reaches stderr led by its level and its name, in order, above the
// threshold the command line or the environment sets; a message made in a
// [loop] call allocates nothing, also when the queue is full.
#include "../text_file.hpp"
#include "test_support.hpp"

#include <softservo/conformance/allocation_counter.hpp>
#include <softservo/log.hpp>
#include <softservo/log_router.hpp>

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

using namespace softservo;
using softservo::testing::host_binary;
using softservo::testing::read_text;
using softservo::testing::run_command;
using softservo::testing::source_path;

namespace {

// Captures what the router writes, for one test; restores stderr and the
// threshold after it.
struct Captured {
  std::vector<std::string> lines;
  LogLevel before = logging::threshold();
  Captured() {
    logging::drain();
    logging::set_sink([this](LogLevel, std::string_view line) { lines.emplace_back(line); });
  }
  ~Captured() {
    logging::drain();
    logging::set_sink({});
    logging::set_threshold(before);
  }
  const std::vector<std::string>& drained() {
    logging::drain();
    return lines;
  }
};

}  // namespace

TEST_CASE("a logger's prefix names its place in the pipeline and its component") {
  CHECK(std::string(Logger("features[1]", "angle").prefix()) == "[features[1]] (angle) ");
  CHECK(std::string(Logger("", "angle").prefix()) == "(angle) ");
  CHECK(std::string(Logger().prefix()).empty());
  // A prefix longer than its room is cut, never overrun.
  const std::string huge(1000, 'x');
  CHECK(std::string(Logger(huge, huge).prefix()).size() == kLogPrefixBytes - 1);
}

TEST_CASE("messages reach the sink in order, led by their level and prefix, from the threshold up") {
  Captured out;
  logging::set_threshold(LogLevel::Info);
  const Logger log("features[1]", "angle");
  log.debug("hidden %d", 1);
  log.info("info %d", 2);
  log.warning("points %d and %d coincide", 0, 1);
  log.error("error %.2f", 0.5);
  log.log(LogLevel::Warning, "%s", "by level");
  CHECK(out.drained() == std::vector<std::string>{"note: [features[1]] (angle) info 2",
                                                  "warning: [features[1]] (angle) points 0 and 1 coincide",
                                                  "error: [features[1]] (angle) error 0.50",
                                                  "warning: [features[1]] (angle) by level"});
  out.lines.clear();
  logging::set_threshold(LogLevel::Debug);
  CHECK(Logger::enabled(LogLevel::Debug));
  log.debug("shown %d", 3);
  logging::set_threshold(LogLevel::Error);
  CHECK_FALSE(Logger::enabled(LogLevel::Warning));
  log.warning("hidden");
  log.error("shown");
  CHECK(out.drained() ==
        std::vector<std::string>{"debug: [features[1]] (angle) shown 3", "error: [features[1]] (angle) shown"});
}

TEST_CASE("write() comes after the queued messages and keeps a text of any length") {
  Captured out;
  logging::set_threshold(LogLevel::Info);
  Logger("tracker", "markers").warning("queued first");
  const std::string details = "first line\n" + std::string(3000, 'd');
  Logger().write(LogLevel::Error, details);
  REQUIRE(out.lines.size() == 2);  // write() drained the queue itself
  CHECK(out.lines[0] == "warning: [tracker] (markers) queued first");
  CHECK(out.lines[1] == "error: " + details);
}

TEST_CASE("a message longer than a record is cut, ending in ...") {
  Captured out;
  logging::set_threshold(LogLevel::Info);
  const std::string long_text(2 * kLogRecordBytes, 'a');
  Logger("estimator", "broyden").warning("%s", long_text.c_str());
  REQUIRE(out.drained().size() == 1);
  CHECK(out.lines[0].size() == kLogRecordBytes - 1);
  CHECK(out.lines[0].starts_with("warning: [estimator] (broyden) aaa"));
  CHECK(out.lines[0].ends_with("a..."));
}

TEST_CASE("a full queue drops messages and the next drain says how many") {
  Captured out;
  logging::set_threshold(LogLevel::Info);
  const std::uint64_t dropped_before = logging::dropped();
  const Logger log("robots[0]", "mock");
  for (std::size_t i = 0; i < logging::kLogQueueRecords + 10; ++i) log.warning("message %zu", i);
  CHECK(logging::dropped() - dropped_before == 10);
  const auto& lines = out.drained();
  REQUIRE(lines.size() == logging::kLogQueueRecords + 1);
  CHECK(lines.front() == "warning: [robots[0]] (mock) message 0");
  CHECK(lines[logging::kLogQueueRecords - 1] == "warning: [robots[0]] (mock) message 255");
  CHECK(lines.back().starts_with("warning: 10 log messages dropped"));
  // Once reported, the count is not reported again.
  out.lines.clear();
  CHECK(out.drained().empty());
}

TEST_CASE("messages of several threads all arrive, each thread's in its order") {
  Captured out;
  logging::set_threshold(LogLevel::Info);
  constexpr int kEach = 100;  // 2 x 100 < the queue: none dropped
  auto speak = [](const char* who) {
    const Logger log(who, "t");
    for (int i = 0; i < kEach; ++i) log.info("%d", i);
  };
  std::thread a(speak, "a"), b(speak, "b");
  a.join();
  b.join();
  const auto& lines = out.drained();
  REQUIRE(lines.size() == 2 * kEach);
  int next_a = 0, next_b = 0;
  for (const auto& line : lines) {
    if (line.starts_with("note: [a] (t) "))
      CHECK(line == "note: [a] (t) " + std::to_string(next_a++));
    else
      CHECK(line == "note: [b] (t) " + std::to_string(next_b++));
  }
  CHECK(next_a == kEach);
  CHECK(next_b == kEach);
}

TEST_CASE("a throttle lets the first message through and then counts what it holds back") {
  LogThrottle once_an_hour(3600.0);
  CHECK(once_an_hour.allow());
  CHECK_FALSE(once_an_hour.allow());
  CHECK_FALSE(once_an_hour.allow());
  CHECK(once_an_hour.take_suppressed() == 2);
  CHECK(once_an_hour.take_suppressed() == 0);
}

TEST_CASE("logging from a loop call does not allocate: formatted, queued, filtered, throttled or dropped") {
  namespace cf = softservo::conformance;
  if (!cf::allocation_counter_works()) {
    MESSAGE("skipped: " << cf::allocation_counter_unavailable_reason());
    return;
  }
  Captured out;
  logging::set_threshold(LogLevel::Info);
  const Logger log("controller", "robust_passivity");
  LogThrottle throttle(3600.0);
  log.warning("warm-up %d", 0);
  out.drained();
  out.lines.clear();
  out.lines.reserve(2 * logging::kLogQueueRecords);  // the sink's own vector is not the logger's heap call
  const double value = 2.5;
  const char* name = "eta0";
  const auto queued = cf::count_allocations(
      [&] {
        log.warning("cycle %d: %s = %.3f (%g)", 42, name, value, value);
        log.info("%ld %u %c %x", 7L, 8u, 'c', 255);
        log.debug("below the threshold %d", 1);
        if (throttle.allow()) log.error("throttled %d", 1);
        if (throttle.allow()) log.error("throttled %d", 2);
      },
      cf::CountedThreads::Calling);
  CHECK(queued.total() == 0);
  CHECK(out.drained().size() == 3);
  // The full queue's path: the message is dropped and counted, still without a heap call.
  for (std::size_t i = 0; i < logging::kLogQueueRecords; ++i) log.warning("fill %zu", i);
  const auto dropped = cf::count_allocations([&] { log.warning("dropped %d", 1); }, cf::CountedThreads::Calling);
  CHECK(dropped.total() == 0);
  out.drained();
}

namespace {

// The linear task with the logging observer (tests/plugins/logging_plugin.cpp).
std::string logging_task(const std::string& observer_keys) {
  const std::string dir = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/log-channel";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/pipe.toml";
  std::ofstream(path) << read_text(source_path("configs/linear_point_2dof.toml"))
                      << "\n[[observers]]\nplugin = \"test.logger\"\n"
                      << observer_keys;
  return path;
}

struct Run {
  int exit_code;
  std::string err;
};

// `softservo run` of that task; its stderr alone.
Run run_logging(const std::string& args, const std::string& env = "", const std::string& observer_keys = "") {
  const std::string dir = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/log-channel";
  const std::string task = logging_task(observer_keys);
  const std::string err = dir + "/stderr.txt";
  const auto r = run_command("(" + env + " " + host_binary() + " --plugin-path " + SOFTSERVO_TEST_PLUGIN_DIR + " run " +
                             task + " --force --out " + dir + "/run " + args + " 2>" + err + ")");
  return {r.exit_code, read_text(err)};
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

const char* const kWarning = "warning: [observers[0]] (test.logger) cycle 3: t = 0.012 s, eta0 = ";
const char* const kNote = "note: [observers[0]] (test.logger) made for m = ";
const char* const kDebug = "debug: [observers[0]] (test.logger) cycle 3: a detail\n";

}  // namespace

TEST_CASE("a plugin's messages reach the host's stderr with their prefix, above the threshold") {
  const Run plain = run_logging("");
  CHECK(plain.exit_code == 0);
  CHECK_MESSAGE(has(plain.err, kWarning), plain.err);
  CHECK(has(plain.err, kNote));
  CHECK_FALSE(has(plain.err, "debug:"));

  const Run verbose = [&] {
    const std::string dir = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/log-channel";
    const std::string err = dir + "/stderr-debug.txt";
    const auto r = run_command("(" + host_binary() + " --log-level debug --plugin-path " + SOFTSERVO_TEST_PLUGIN_DIR +
                               " run " + logging_task("") + " --force --out " + dir + "/run 2>" + err + ")");
    return Run{r.exit_code, read_text(err)};
  }();
  CHECK(verbose.exit_code == 0);
  CHECK_MESSAGE(has(verbose.err, kDebug), verbose.err);
  CHECK(has(verbose.err, kWarning));

  // --quiet keeps warnings and errors; --log-level error keeps errors only;
  // the environment variable sets it when the command line does not.
  const Run quiet = run_logging("--quiet");
  CHECK(has(quiet.err, kWarning));
  CHECK_FALSE(has(quiet.err, kNote));
  const Run errors_only = run_logging("", "SOFTSERVO_LOG_LEVEL=error");
  CHECK(errors_only.exit_code == 0);
  CHECK_MESSAGE(errors_only.err.empty(), errors_only.err);
  const Run bad_env = run_logging("", "SOFTSERVO_LOG_LEVEL=loud");
  CHECK(has(bad_env.err,
            "warning: SOFTSERVO_LOG_LEVEL=loud is not a level (debug, info, warning or error); info is used\n"));
  CHECK(has(bad_env.err, kWarning));
}

TEST_CASE("--log-level on the command line wins over the environment; a bad level is a usage error") {
  const std::string dir = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/log-channel";
  const std::string err = dir + "/stderr-cli.txt";
  const auto r = run_command("(SOFTSERVO_LOG_LEVEL=error " + host_binary() + " --log-level info --plugin-path " +
                             SOFTSERVO_TEST_PLUGIN_DIR + " run " + logging_task("") + " --force --out " + dir +
                             "/run 2>" + err + ")");
  CHECK(r.exit_code == 0);
  CHECK(has(read_text(err), kWarning));
  const auto bad = run_command(host_binary() + " --log-level loud plugins");
  CHECK(bad.exit_code == 2);
  CHECK_MESSAGE(bad.output.starts_with("error: --log-level"), bad.output);
}

TEST_CASE("a flood from one loop call is cut at the queue's size and reported; the run goes on") {
  const Run flood = run_logging("", "", "flood = 1000\n");
  CHECK(flood.exit_code == 0);
  CHECK(has(flood.err, "warning: [observers[0]] (test.logger) flood 0\n"));
  CHECK_MESSAGE(has(flood.err, " log messages dropped (more than 256 made between two writes)\n"), flood.err);
}
