// TwoWaySplit: both halves run exactly once per job, their writes are seen by
// the caller, exceptions from either half reach the caller, the helper that
// comes too late leaves its half to the caller, and a posted job runs on the
// helper until wait() (or the destructor) finishes it.
#include "sim/two_way_split.hpp"

#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

using softservo::sim::TwoWaySplit;

namespace {

// How long a slow half 0 (or the test) waits for half 1 to start on the
// other thread. Generous: under ctest -j2 the helper's core runs another
// test, and the helper may wait for it a few milliseconds.
constexpr auto kPatience = std::chrono::milliseconds(200);

bool wait_for(const std::atomic<bool>& flag) {
  const auto until = std::chrono::steady_clock::now() + kPatience;
  while (!flag.load() && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  return flag.load();
}

struct Counts {
  int calls[2] = {0, 0};
  long sum[2] = {0, 0};
  int throw_in = -1;  // half that throws, or -1
  bool slow = false;  // half 0 first waits for half 1 to start (on the other thread)
  std::atomic<bool> half1_started{false};
};

void count(void* c, int half) {
  auto* k = static_cast<Counts*>(c);
  if (half == 1) k->half1_started = true;
  if (half == 0 && k->slow) wait_for(k->half1_started);
  ++k->calls[half];
  for (int i = 0; i < 1000; ++i) k->sum[half] += i;  // plain writes the caller must see after run()
  if (half == k->throw_in) throw std::runtime_error(half == 0 ? "half 0" : "half 1");
}

}  // namespace

TEST_CASE("every job runs each half once, and the caller sees both halves' writes") {
  TwoWaySplit split;
  for (int job = 0; job < 2000; ++job) {
    Counts c;
    c.slow = job % 100 == 0;  // now and then a slow half 0: the helper surely takes half 1
    split.run(&count, &c);
    REQUIRE(c.calls[0] == 1);
    REQUIRE(c.calls[1] == 1);
    REQUIRE(c.sum[0] == 499500);
    REQUIRE(c.sum[1] == 499500);
  }
  CHECK(split.helped() + split.alone() == 2000);
  CHECK(split.helped() >= 20);  // the slow jobs at least
}

TEST_CASE("an exception in either half reaches the caller after both halves ran") {
  TwoWaySplit split;
  for (int half : {0, 1}) {
    for (int rep = 0; rep < 50; ++rep) {
      Counts c;
      c.throw_in = half;
      c.slow = rep % 10 == 0;
      CHECK_THROWS_WITH_AS(split.run(&count, &c), half == 0 ? "half 0" : "half 1", std::runtime_error);
      CHECK(c.calls[0] == 1);
      CHECK(c.calls[1] == 1);
    }
  }
  Counts c;  // and it still works afterwards
  split.run(&count, &c);
  CHECK(c.calls[0] + c.calls[1] == 2);
}

TEST_CASE("destroyed idle or right after a job, it stops its helper (a hang here is the failure)") {
  int jobs = 0;
  for (int i = 0; i < 50; ++i) {
    TwoWaySplit split;
    if (i % 2) {
      Counts c;
      split.run(&count, &c);
      jobs += c.calls[0] + c.calls[1];
    }
  }
  CHECK(jobs == 50);
}

TEST_CASE("prepare() before a job: the helper waits for it awake; a prepare() with no job after it is harmless") {
  TwoWaySplit split;
  long helped_before = 0;
  for (int job = 0; job < 200; ++job) {
    split.prepare();
    if (job % 4 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));  // a control cycle or so
    Counts c;
    c.slow = job % 10 == 0;
    split.run(&count, &c);
    REQUIRE(c.calls[0] == 1);
    REQUIRE(c.calls[1] == 1);
  }
  helped_before = split.helped();
  CHECK(helped_before >= 20);  // the slow jobs at least (in practice nearly all)
  // Announced, then no job for longer than the helper waits: it sleeps again, and the next job still runs.
  split.prepare();
  std::this_thread::sleep_for(std::chrono::microseconds(2 * TwoWaySplit::kLingerMicros));
  Counts c;
  split.run(&count, &c);
  CHECK(c.calls[0] + c.calls[1] == 2);
  CHECK(split.helped() + split.alone() == 201);
}

TEST_CASE("post() then wait(): the helper runs a posted job while the caller goes on; wait() finishes it") {
  TwoWaySplit split;
  split.wait();     // nothing posted: returns at once
  int started = 0;  // jobs whose half 1 the helper had begun before wait()
  for (int job = 0; job < 200; ++job) {
    Counts c;
    split.post(&count, &c);
    CHECK(split.posted());
    if (job % 2 == 0) started += wait_for(c.half1_started);  // the caller busy elsewhere meanwhile
    split.wait();
    CHECK_FALSE(split.posted());
    REQUIRE(c.calls[0] == 1);
    REQUIRE(c.calls[1] == 1);
    REQUIRE(c.sum[0] == 499500);
    REQUIRE(c.sum[1] == 499500);
  }
  CHECK(split.helped() + split.alone() == 200);
  CHECK(started >= 50);  // in practice all 100
  CHECK(split.helped() >= started);
  // Exceptions from the halves reach wait(), whoever ran them.
  for (int half : {0, 1}) {
    Counts c;
    c.throw_in = half;
    split.post(&count, &c);
    std::this_thread::sleep_for(std::chrono::microseconds(2000));
    CHECK_THROWS_WITH_AS(split.wait(), half == 0 ? "half 0" : "half 1", std::runtime_error);
    CHECK(c.calls[0] + c.calls[1] == 2);
  }
}

TEST_CASE("destroyed with a posted job never waited for, it runs the job to the end first") {
  for (int i = 0; i < 20; ++i) {
    Counts c;
    c.slow = i % 2;
    {
      TwoWaySplit split;
      split.post(&count, &c);
    }
    REQUIRE(c.calls[0] == 1);
    REQUIRE(c.calls[1] == 1);
  }
}
