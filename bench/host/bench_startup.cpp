// Start-up time of the host: from exec to the SIGINT
// handler in place (main()'s first statement; the dynamic loading before it
// is the window in which a signal still kills the process), to the first
// control cycle on disk (log.csv's first row, a wall-clock run), and a
// whole `softservo --help`. The first cycle is timed twice, interleaved:
// as the host runs (only the libraries the pipeline uses loaded, from the
// cached scan) and with SOFTSERVO_PLUGIN_PROBE=off, which loads every
// library on the path. Ten runs each; printed, never asserted.
#include "../../tests/signal_ready.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

pid_t spawn(const std::vector<std::string>& args, bool load_every_library = false) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (load_every_library) setenv("SOFTSERVO_PLUGIN_PROBE", "off", 1);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

bool has_first_row(const std::string& log) {
  std::ifstream in(log);
  std::string line;
  return std::getline(in, line) && std::getline(in, line) && !line.empty();
}

struct Sample {
  double handler_ms = -1, first_cycle_ms = -1, help_ms = -1;
};

Sample measure(const std::string& host, const std::string& config, const std::string& out, bool load_every_library) {
  Sample s;
  fs::remove_all(out);
  const auto t0 = Clock::now();
  const pid_t pid =
      spawn({host, "run", config, "--quiet", "--clock", "wall", "--set", "task.duration=30", "--out", out},
            load_every_library);
  while (ms_since(t0) < 10000) {
    if (s.handler_ms < 0 && softservo::testing::catches_signal(pid, SIGINT, host)) s.handler_ms = ms_since(t0);
    if (s.handler_ms >= 0 && has_first_row(out + "/log.csv")) {
      s.first_cycle_ms = ms_since(t0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
  kill(pid, SIGINT);
  waitpid(pid, nullptr, 0);
  const auto t1 = Clock::now();
  const pid_t help = spawn({host, "--help"});
  waitpid(help, nullptr, 0);
  s.help_ms = ms_since(t1);
  return s;
}

void print(const char* what, std::vector<double> v) {
  std::sort(v.begin(), v.end());
  std::printf("  %-44s median %7.1f ms   min %7.1f   max %7.1f\n", what, v[v.size() / 2], v.front(), v.back());
}

}  // namespace

int main(int argc, char** argv) {
  const std::string host = argc > 1 ? argv[1] : std::string(SOFTSERVO_BINARY_DIR) + "/bin/softservo";
  const std::string config = std::string(SOFTSERVO_SOURCE_DIR) + "/configs/linear_point_2dof.toml";
  const std::string out =
      (fs::temp_directory_path() / ("softservo-bench-startup-" + std::to_string(getpid()))).string();
  std::vector<double> handler, first, first_all, help;
  for (int i = 0; i < 10; ++i) {
    const Sample s = measure(host, config, out, false);
    handler.push_back(s.handler_ms);
    first.push_back(s.first_cycle_ms);
    help.push_back(s.help_ms);
    first_all.push_back(measure(host, config, out, true).first_cycle_ms);
  }
  fs::remove_all(out);
  std::printf("start-up of %s (10 runs)\n", host.c_str());
  print("exec -> SIGINT handler installed", handler);
  print("exec -> first control cycle in log.csv", first);
  print("  the same, every library loaded (probe off)", first_all);
  print("softservo --help, exec to exit", help);
  return 0;
}
