// The wall-clock loop: the triple buffer hands over whole values without
// waiting, and a short 250 Hz run reports its timing in summary.json.
#include "../faults/run_support.hpp"
#include "realtime/triple_buffer.hpp"

#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <thread>

using namespace softservo;
using namespace softservo::testing;
using softservo::host::FaultCause;
using softservo::host::StopKind;

// The linear task with a larger saturation r and a smaller damping C (p
// settles at r/C): it converges in about 4 s instead of 13.5 s.
const std::vector<std::string> kFast{"controller.limit=200.0", "controller.damping=2.0", "task.duration=10.0"};

TEST_CASE("triple buffer: the consumer only ever sees whole, newer values") {
  struct Pair {
    long a = 0, b = 0;
  };
  softservo::host::rt::TripleBuffer<Pair> buf(Pair{});
  std::atomic<bool> done{false};
  std::thread producer([&] {
    for (long i = 1; i <= 200000; ++i) {
      Pair& p = buf.write_slot();
      p.a = i;
      p.b = -i;
      buf.publish();
    }
    done = true;
  });
  long last = 0, torn = 0, backwards = 0, updates = 0;
  for (;;) {
    const bool finished = done.load();  // read before update(): nothing published after it is missed
    if (buf.update()) {
      ++updates;
      const Pair& p = buf.read();
      if (p.a != -p.b) ++torn;
      if (p.a <= last) ++backwards;
      last = p.a;
    } else if (finished) {
      break;
    }
  }
  producer.join();
  CHECK(torn == 0);
  CHECK(backwards == 0);
  CHECK(updates > 0);
  CHECK(buf.read().a == 200000);  // the newest value is never lost
}

TEST_CASE("wall clock at 250 Hz: converges, reports compute time, jitter, deadline misses and overruns") {
  auto o = run_config("configs/linear_point_2dof.toml", "", kFast, "realtime-wall", host::Clock::Wall);
  const auto& r = o.result;
  CHECK(r.converged);
  CHECK(r.clock == "wall");
  // Real time: loop time and wall time agree within a few periods.
  CHECK(r.wall_time_s >= r.time_s);
  CHECK(r.wall_time_s < r.time_s + 0.5);
  CHECK(r.cycle_time_us.median > 0.0);
  CHECK(r.cycle_time_us.p99 >= r.cycle_time_us.median);
  CHECK(r.jitter_us.max >= r.jitter_us.p99);
  nlohmann::json s = nlohmann::json::parse(std::ifstream(o.dir + "/summary.json"));
  for (const char* key : {"cycle_time_us", "jitter_us"})
    for (const char* stat : {"median", "p99", "max"}) CHECK(s[key][stat].is_number());
  CHECK(s["deadline_misses"].is_number_integer());
  CHECK(s["overruns"].is_number_integer());
  // The realtime settings as granted: the timer slack of 1 ns is always
  // permitted (0 when this thread has a real-time policy: the kernel gives
  // such threads no slack, and an earlier test may have granted SCHED_FIFO).
  CHECK(s["realtime"]["timer_slack_ns"].get<long>() <= 1);
  CHECK(s["realtime"]["timer_slack_ns"].get<long>() >= 0);
  CHECK(s["realtime"]["spin_us"] == 0);
  CHECK(s["realtime"]["priority"] == 0);
  CHECK(s["realtime"]["cpu"] == -1);
  CHECK(s["realtime"]["acquisition_thread"].is_boolean());
  MESSAGE("250 Hz, " << r.cycles << " cycles: compute median " << r.cycle_time_us.median << " us, p99 "
                     << r.cycle_time_us.p99 << " us; jitter median " << r.jitter_us.median << " us, p99 "
                     << r.jitter_us.p99 << " us, max " << r.jitter_us.max << " us; deadline misses "
                     << r.deadline_misses << ", overruns " << r.overruns);
  const LogCheck c = check_log(o, 2);
  CHECK(c.complete);
}

TEST_CASE("an observer's time is the cycle's: one that blocks on_cycle shows as overruns, not only deadline misses") {
  // Blocks 50 ms (12.5 periods) every 25th cycle: each such cycle overruns,
  // however fast the machine (the sleep is at least 50 ms).
  struct Blocking final : Observer {
    void on_cycle(const ObserverView& v) override {
      if (v.cycle % 25 == 24) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        ++blocked;
      }
    }
    long blocked = 0;
  };
  auto blocking = std::make_shared<Blocking>();
  auto o = run_config("configs/linear_point_2dof.toml", "", {"task.duration=1.0"}, "realtime-blocking-observer",
                      host::Clock::Wall, {blocking});
  const auto& r = o.result;
  MESSAGE(blocking->blocked << " blocking cycles: " << r.overruns << " overruns, " << r.deadline_misses
                            << " deadline misses, cycle time max " << r.cycle_time_us.max << " us");
  CHECK(blocking->blocked >= 10);
  CHECK(r.overruns >= blocking->blocked);
  CHECK(r.cycle_time_us.max >= 50000.0);
}

TEST_CASE("real-time requests that are not permitted are warnings, never failures") {
  // SCHED_FIFO is refused without privileges, CPU 1023 on a small machine (mlockall is left
  // out: under AddressSanitizer it would try to lock the shadow memory);
  // the run must go on regardless.
  auto o = run_config("configs/linear_point_2dof.toml", "[realtime]\npriority = 10\ncpu = 1023\nlock_memory = false\n",
                      {"task.duration=0.5"}, "realtime-refused", host::Clock::Wall);
  CHECK(o.result.stop.is(StopKind::Timeout));
  CHECK(o.result.cycles == 126);
}

TEST_CASE("wall clock with the acquisition thread off runs the tracker in the control thread") {
  auto o = run_config("configs/linear_point_2dof.toml", "[realtime]\nacquisition_thread = false\n", kFast,
                      "realtime-inline", host::Clock::Wall);
  CHECK(o.result.converged);
}

TEST_CASE("[realtime] spin_us: the spin tail never wakes a cycle early, and it is reported") {
  // 250 Hz with a 500 us spin tail: each cycle starts at or after its
  // deadline (the busy-wait ends on the clock), so the loop converges as
  // without it; the summary says what was applied.
  auto o = run_config("configs/linear_point_2dof.toml", "[realtime]\nspin_us = 500\n", kFast, "realtime-spin",
                      host::Clock::Wall);
  CHECK(o.result.converged);
  CHECK(o.result.realtime.spin_us == 500);
  nlohmann::json s = nlohmann::json::parse(std::ifstream(o.dir + "/summary.json"));
  CHECK(s["realtime"]["spin_us"] == 500);
  CHECK(s["realtime"]["timer_slack_ns"].get<long>() <= 1);  // 0 under a real-time policy
  // Virtual time applies none of it.
  auto v = run_config("configs/linear_point_2dof.toml", "[realtime]\nspin_us = 500\n", {"task.duration=0.1"},
                      "realtime-spin-virtual");
  nlohmann::json sv = nlohmann::json::parse(std::ifstream(v.dir + "/summary.json"));
  CHECK(sv["realtime"]["timer_slack_ns"].is_null());
}

TEST_CASE("[realtime] spin_us as long as the period is a located config error with a suggestion") {
  auto reg = registry();
  const std::string path = source_path("configs/linear_point_2dof.toml");
  try {
    host::ConfigDocument::parse(read_text(path) + "\n[realtime]\nspin_us = 4000\n", path, {}).resolve(*reg);
    FAIL("accepted spin_us = the period");
  } catch (const std::exception& e) {
    const std::string what = e.what();
    CHECK(what.rfind(path + ":", 0) == 0);  // file:line:col first
    CHECK(what.find("spin_us") != std::string::npos);
    CHECK(what.find("not shorter than the period 4000 us") != std::string::npos);
    CHECK(what.find("spin_us = 400") != std::string::npos);
  }
}
