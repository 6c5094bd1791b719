// log.csv is written in batches by a writer thread (run/csv_log.hpp): every
// row reaches the file on a normal close, and a SIGKILL loses at most the
// ring's kBufferRows rows — checked by a run that kills itself mid-flight.
#include "../faults/run_support.hpp"
#include "report/run_data.hpp"
#include "run/csv_log.hpp"

#include <doctest/doctest.h>

#include <softservo/process.hpp>

#include <csignal>

using namespace softservo;
using namespace softservo::testing;

namespace {

// Kills its own process with SIGKILL inside the n-th command: the loop is
// then mid-cycle, with rows 0 .. n-2 finished and handed to the log.
class KillingRobot final : public Robot {
 public:
  KillingRobot(std::shared_ptr<Robot> inner, long kill_at) : inner_(std::move(inner)), kill_at_(kill_at) {}
  int dof() const override { return inner_->dof(); }
  void start() override { inner_->start(); }
  void read(VectorRef x) override { inner_->read(x); }
  Status command(VectorCRef u, double dt) override {
    if (++commands_ == kill_at_) raise(SIGKILL);
    return inner_->command(u, dt);
  }
  Status stop() override { return inner_->stop(); }
  double max_velocity() const override { return inner_->max_velocity(); }

 private:
  std::shared_ptr<Robot> inner_;
  long kill_at_, commands_ = 0;
};

// Runs the linear task in a child process that SIGKILLs itself in command
// number `kill_at`; returns the run directory.
std::string run_and_kill(const std::string& name, host::Clock clock, const std::vector<std::string>& overrides,
                         long kill_at) {
  const std::string dir = out_dir(name);
  ChildProcess child = ChildProcess::fork([&](int) {
    try {
      auto reg = registry();
      const std::string path = source_path("configs/linear_point_2dof.toml");
      auto cfg = host::ConfigDocument::parse(read_text(path), path, overrides).resolve(*reg);
      auto p = host::Pipeline::build(cfg, *reg);
      p.robots.front().robot = std::make_shared<KillingRobot>(p.robots.front().robot, kill_at);
      host::RunOptions opt;
      opt.out_dir = dir;
      opt.clock = clock;
      opt.quiet = true;
      host::run_pipeline(p, cfg, opt);
    } catch (...) {
    }
    return 3;  // only reached when the kill did not happen
  });
  const ChildExit& e = child.wait();
  CAPTURE(e.describe());
  CHECK(e.signal == SIGKILL);
  return dir;
}

}  // namespace

TEST_CASE("CsvLog: every row of a run longer than the ring reaches the file, in order, on close") {
  const std::string dir = out_dir("csv-log-close");
  std::filesystem::create_directories(dir);
  const long n = 5 * static_cast<long>(host::CsvLog::kBufferRows) + 17;
  {
    host::CsvLog log;
    log.open(dir + "/log.csv", {"t", "a", "b"});
    for (long i = 0; i < n; ++i) {
      log.push(static_cast<double>(i));
      log.push(0.5 * static_cast<double>(i));
      if (i % 2) log.push(-1.0);  // every other row short by one: padded with nan
      log.end_row();
    }
    log.close();
    CHECK(log.ok());
  }
  const Log log = read_log(dir);
  CHECK(log.columns == std::vector<std::string>{"t", "a", "b"});
  REQUIRE(static_cast<long>(log.rows.size()) == n);
  bool in_order = true, padded = true;
  for (long i = 0; i < n; ++i) {
    const auto& r = log.rows[static_cast<std::size_t>(i)];
    in_order = in_order && r[0] == static_cast<double>(i) && r[1] == 0.5 * static_cast<double>(i);
    padded = padded && (i % 2 ? r[2] == -1.0 : std::isnan(r[2]));
  }
  CHECK(in_order);
  CHECK(padded);
}

TEST_CASE("SIGKILL loses at most kBufferRows rows of log.csv, and what is left reads back") {
  struct Case {
    const char* name;
    host::Clock clock;
    std::vector<std::string> overrides;
    long kill_at;
  };
  // Virtual time: the loop outruns the disk, so the ring is full and the
  // writer as far behind as it can get. Wall clock at 1 kHz: a real run.
  const std::vector<Case> cases{
      {"kill-virtual", host::Clock::Virtual, {"task.duration=1000", "task.tolerance=1e-12"}, 20000},
      {"kill-wall-1khz", host::Clock::Wall, {"task.period=0.001", "task.duration=60", "task.tolerance=1e-12"}, 700},
  };
  for (const auto& c : cases) {
    const std::string name = c.name;
    CAPTURE(name);
    const std::string dir = run_and_kill(c.name, c.clock, c.overrides, c.kill_at);
    const std::string text = read_text(dir + "/log.csv");
    const long finished = c.kill_at - 1;                                // rows 0 .. kill_at-2 were handed to the log
    const long lines = std::count(text.begin(), text.end(), '\n') - 1;  // whole rows after the header
    MESSAGE(name << ": " << lines << " of " << finished
                 << " rows in the file after SIGKILL (bound: " << host::CsvLog::kBufferRows << " lost)");
    CHECK(lines <= finished);
    CHECK(lines >= finished - static_cast<long>(host::CsvLog::kBufferRows));
    // The rows that are there are the first ones, whole and in order.
    const host::RunData r = host::load_run(dir);
    REQUIRE(static_cast<long>(r.rows()) == lines);
    const auto& t = r.col(host::LogGroup::t);
    const double dt = c.clock == host::Clock::Wall ? 0.001 : 0.004;
    bool consecutive = true;
    for (std::size_t i = 0; i < t.size(); ++i)
      consecutive = consecutive && std::abs(t[i] - dt * static_cast<double>(i)) < 1e-9;
    CHECK(consecutive);
  }
}
