// Wall-clock loop timing against the platform's floor, measured in the same
// run: the linear point task with the mock robot at 250 Hz (the paper's
// 4 ms) and 1 kHz, and, next to it, a bare clock_nanosleep loop at the same
// rate with the kernel's default timer slack and with 1 ns (what the
// softservo loop sets). At 1 kHz both are also run with a spin tail
// ([realtime] spin_us; SOFTSERVO_BENCH_SPIN_US, 100 by default).
//
// Each row prints the wake-up jitter |actual − planned| (median, p99, max),
// the CPU the process used (% of one core: the spin tail's cost shows
// here), and p99 / floor p99, where the floor is the bare loop with the same
// slack and spin tail. The loop rows also print the cycle's compute time,
// deadline misses and overruns. A few seconds per row (5 s by default;
// SOFTSERVO_BENCH_SECONDS=60 for a one-minute run). Numbers are printed,
// never asserted; on a machine shared with other work compare the ratios of
// one run, not absolute figures across runs.
//
// The task tolerance is set out of reach so every run lasts its whole
// duration in the control phase (no early convergence).
#include "config/document.hpp"
#include "plugin/registry.hpp"
#include "realtime/deadline_sleep.hpp"
#include "realtime/timer_slack.hpp"
#include "run/loop.hpp"

#include <fmt/format.h>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

using namespace softservo;

namespace {

double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return s(u.ru_utime) + s(u.ru_stime);
}

struct Figures {
  double median = 0, p99 = 0, max = 0, cpu_percent = 0;
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

// The platform floor: nothing but sleeping to absolute deadlines, the way
// the softservo loop does (softservo::host::rt::sleep_until), timed the same way.
Figures bare_loop(double hz, long slack_ns, long spin_us, double seconds) {
  const long before = softservo::host::rt::timer_slack_ns();
  softservo::host::rt::set_timer_slack_ns(slack_ns);  // 0: the thread's default
  const long period_ns = std::lround(1e9 / hz);
  const long cycles = std::lround(seconds * hz);
  std::vector<double> late;
  late.reserve(static_cast<std::size_t>(cycles));
  const double cpu0 = process_cpu_s();
  const auto w0 = std::chrono::steady_clock::now();
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  for (long n = 0; n < cycles; ++n) {
    softservo::host::rt::sleep_until(next, spin_us * 1000L);
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    late.push_back(std::abs(softservo::host::rt::seconds(now) - softservo::host::rt::seconds(next)) * 1e6);
    next = softservo::host::rt::add_ns(next, period_ns);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  Figures f{quantile(late, 0.5), quantile(late, 0.99), *std::max_element(late.begin(), late.end()),
            100.0 * (process_cpu_s() - cpu0) / wall};
  softservo::host::rt::set_timer_slack_ns(before);
  return f;
}

void print_row(const std::string& what, double hz, long cycles, const Figures& jitter, double floor_p99,
               const std::string& compute) {
  fmt::print("{:>5.0f}Hz {:>7} | {:>7.1f} {:>7.1f} {:>7.1f} | {:>5.0f}% | {:>6} | {:<31} | {}\n", hz, cycles,
             jitter.median, jitter.p99, jitter.max, jitter.cpu_percent,
             floor_p99 > 0 ? fmt::format("{:.2f}x", jitter.p99 / floor_p99) : std::string("-"), compute, what);
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 5.0;
  if (const char* env = std::getenv("SOFTSERVO_BENCH_SECONDS")) seconds = std::atof(env);
  if (argc > 1) seconds = std::atof(argv[1]);
  if (!(seconds > 0)) seconds = 5.0;
  long spin_us = 100;
  if (const char* env = std::getenv("SOFTSERVO_BENCH_SPIN_US")) spin_us = std::atol(env);

  host::Registry reg;
  reg.add_directory(SOFTSERVO_PLUGIN_DIR);
  const std::string path = std::string(SOFTSERVO_SOURCE_DIR) + "/configs/linear_point_2dof.toml";
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();

  fmt::print("wall-clock loop vs the platform floor (bare clock_nanosleep loop), {:.0f} s per row\n", seconds);
  fmt::print("default timer slack of this thread: {} ns\n", softservo::host::rt::timer_slack_ns());
  fmt::print("{:>7} {:>7} | {:>23} | {:>6} | {:>6} | {:<31} | {}\n", "rate", "cycles", "jitter us (med/p99/max)", "CPU",
             "p99/fl", "compute us (med/p99/max) miss ovr", "what");

  auto run_loop = [&](double hz, bool threaded, long spin) {
    const std::vector<std::string> overrides{fmt::format("task.period={}", 1.0 / hz),
                                             fmt::format("task.duration={}", seconds), "task.tolerance=1e-12",
                                             fmt::format("realtime.acquisition_thread={}", threaded ? "true" : "false"),
                                             fmt::format("realtime.spin_us={}", spin)};
    auto cfg = host::ConfigDocument::parse(text.str(), path, overrides).resolve(reg);
    auto p = host::Pipeline::build(cfg, reg);
    host::RunOptions opt;
    opt.clock = host::Clock::Wall;
    opt.quiet = true;
    const auto dir =
        std::filesystem::temp_directory_path() / fmt::format("softservo-bench-rt-{}", static_cast<int>(hz));
    opt.out_dir = dir.string();  // logging on, as in a real run
    const double cpu0 = process_cpu_s();
    const auto r = host::run_pipeline(p, cfg, opt);
    std::filesystem::remove_all(dir);
    const Figures f{r.jitter_us.median, r.jitter_us.p99, r.jitter_us.max,
                    100.0 * (process_cpu_s() - cpu0) / std::max(r.wall_time_s, 1e-9)};
    return std::make_pair(r, f);
  };

  for (const double hz : {250.0, 1000.0}) {
    std::vector<long> spins{0};
    if (hz == 1000.0 && spin_us > 0) spins.push_back(spin_us);
    for (const long spin : spins) {
      const std::string tail = spin > 0 ? fmt::format(", spin tail {} us", spin) : "";
      if (spin == 0) {
        const Figures def = bare_loop(hz, 0, 0, seconds);
        print_row("floor: bare loop, default slack", hz, std::lround(seconds * hz), def, 0.0, "");
      }
      const Figures floor = bare_loop(hz, 1, spin, seconds);
      print_row("floor: bare loop, slack 1 ns" + tail, hz, std::lround(seconds * hz), floor, 0.0, "");
      for (const bool threaded : {true, false}) {
        const auto [r, f] = run_loop(hz, threaded, spin);
        print_row(std::string("softservo loop, ") +
                      (threaded ? "tracker on its own thread" : "tracker in the control thread") + tail,
                  hz, r.cycles, f, floor.p99,
                  fmt::format("{:>6.1f} {:>6.1f} {:>7.1f} {:>3} {:>3}", r.cycle_time_us.median, r.cycle_time_us.p99,
                              r.cycle_time_us.max, r.deadline_misses, r.overruns));
      }
    }
  }
  fmt::print("p99/fl: the row's jitter p99 over the floor's (bare loop, slack 1 ns, same spin tail), same run.\n");
  return 0;
}
