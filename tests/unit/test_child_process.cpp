// softservo/process.hpp: the one way the host, the plugins and the tests
// start a child — argv without a shell (a quote in an argument is just a
// character), its own process group (a timeout ends the whole tree),
// captured or redirected output, how it ended by name, and a forked body's
// result pipe for the load probe and the conformance kit.
#include <softservo/process.hpp>

#include <doctest/doctest.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <sys/resource.h>
#include <unistd.h>

using namespace softservo;
namespace fs = std::filesystem;

namespace {

std::string work_dir(const std::string& name) {
  const fs::path d = fs::path(SOFTSERVO_BINARY_DIR) / "test-runs" / "child-process" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A process is gone once it has no /proc entry, or one of a zombie (its
// parent, init by then, has yet to reap it).
bool gone(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  if (!stat) return true;
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  return close != std::string::npos && close + 2 < text.size() && text[close + 2] == 'Z';
}

// Waits (bounded, generously) for the process to go: true when it went.
bool goes(pid_t pid) {
  for (int i = 0; i < 2000 && !gone(pid); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  return gone(pid);
}

}  // namespace

TEST_CASE("process: argv reaches the program as it is — quotes, spaces, $ and ; are characters") {
  const std::vector<std::string> args{"it's", "a \"quoted\" word", "$HOME", "; rm -rf x", "", "*"};
  std::vector<std::string> argv{"printf", "[%s]\\n"};
  argv.insert(argv.end(), args.begin(), args.end());
  const ProcessResult r = run_process(argv);
  CHECK(r.exit.success());
  CHECK(r.exit.describe() == "exit code 0");
  CHECK(r.out == "[it's]\n[a \"quoted\" word]\n[$HOME]\n[; rm -rf x]\n[]\n[*]\n");
  CHECK(r.err.empty());
}

TEST_CASE("process: exit codes, signals by name, stdout and stderr apart or together") {
  const ProcessResult three = run_process({"sh", "-c", "echo out; echo err >&2; exit 3"});
  CHECK(three.exit.exit_code == 3);
  CHECK(three.exit.signal == 0);
  CHECK_FALSE(three.exit.success());
  CHECK(three.exit.describe() == "exit code 3");
  CHECK(three.out == "out\n");
  CHECK(three.err == "err\n");

  ChildOptions merged;
  merged.out = ChildStream::capture;
  merged.err = ChildStream::to_stdout;
  const ProcessResult both = run_process({"sh", "-c", "echo one; echo two >&2; echo three"}, merged);
  CHECK(both.out == "one\ntwo\nthree\n");

  const ProcessResult killed = run_process({"sh", "-c", "ulimit -c 0; kill -SEGV $$"});
  CHECK(killed.exit.signal == SIGSEGV);
  CHECK(killed.exit.exit_code == -1);
  CHECK(killed.exit.describe() == "killed by signal 11 (SIGSEGV)");
  CHECK(signal_name(SIGKILL) == "SIGKILL");
  CHECK(signal_name(SIGTRAP) == "SIGTRAP");
  CHECK(signal_name(0x7ff) == "signal 2047");
}

TEST_CASE("process: a program that cannot be started is a SpawnError naming it, not exit 127") {
  try {
    ChildProcess::spawn({"softservo-no-such-program"});
    FAIL("started a program that does not exist");
  } catch (const SpawnError& e) {
    CHECK(e.error_number() == ENOENT);
    CHECK(std::string(e.what()).find("cannot start softservo-no-such-program") == 0);
  }
  const std::string dir = work_dir("not-executable");
  std::ofstream(dir + "/script.sh") << "#!/bin/sh\necho hi\n";
  try {
    ChildProcess::spawn({dir + "/script.sh"});
    FAIL("started a file without execute permission");
  } catch (const SpawnError& e) {
    CHECK(e.error_number() == EACCES);
  }
  CHECK_THROWS_AS(ChildProcess::spawn({}), SpawnError);
}

TEST_CASE("process: output to a file, stdin from /dev/null, the environment added to") {
  const std::string dir = work_dir("file");
  ChildOptions o;
  o.out = ChildStream::file;
  o.err = ChildStream::to_stdout;
  o.output_file = dir + "/out.txt";
  o.environment = {"SOFTSERVO_TEST_VALUE=a b", "PATH=" + std::string(std::getenv("PATH"))};
  ChildProcess c = ChildProcess::spawn({"sh", "-c", "echo \"$SOFTSERVO_TEST_VALUE\"; cat; echo done >&2"}, o);
  CHECK(c.wait().success());
  CHECK(read(dir + "/out.txt") == "a b\ndone\n");  // cat read an empty stdin

  o.output_file = dir + "/no-such-dir/out.txt";
  CHECK_THROWS_AS(ChildProcess::spawn({"true"}, o), Error);
}

TEST_CASE("process: a timeout ends the child's whole tree, and says so") {
  const std::string dir = work_dir("timeout");
  ChildOptions o;
  o.timeout_s = 0.3;
  // A grandchild that would outlive a kill of the child alone.
  ChildProcess c = ChildProcess::spawn({"sh", "-c", "sleep 100 & echo $! > '" + dir + "/grandchild'; wait"}, o);
  const ChildExit& e = c.wait();
  CHECK(e.timed_out);
  CHECK(e.signal == SIGKILL);
  CHECK(e.describe() == "timed out after 0.3 s");
  const pid_t grandchild = std::atoi(read(dir + "/grandchild").c_str());
  REQUIRE(grandchild > 0);
  CHECK(goes(grandchild));

  // With a grace period the tree gets SIGTERM first; one that ignores it gets SIGKILL after.
  ChildOptions graceful;
  graceful.timeout_s = 0.2;
  graceful.grace_s = 0.2;
  ChildProcess stubborn = ChildProcess::spawn({"sh", "-c", "trap '' TERM; sleep 100 & wait; wait"}, graceful);
  const ChildExit& s = stubborn.wait();
  CHECK(s.timed_out);
  CHECK(s.signal == SIGKILL);
  ChildProcess polite = ChildProcess::spawn({"sleep", "100"}, graceful);
  CHECK(polite.wait().signal == SIGTERM);
}

TEST_CASE("process: when the child ends, what it left in its group goes too") {
  const std::string dir = work_dir("leftover");
  ChildProcess c = ChildProcess::spawn({"sh", "-c", "sleep 100 & echo $! > '" + dir + "/left'"});
  CHECK(c.wait().success());
  const pid_t left = std::atoi(read(dir + "/left").c_str());
  REQUIRE(left > 0);
  CHECK(goes(left));
}

TEST_CASE("process: terminate, kill and signal reach a running child") {
  ChildProcess t = ChildProcess::spawn({"sleep", "100"});
  CHECK_FALSE(t.poll());
  CHECK(t.pid() > 0);
  CHECK(t.terminate(5.0).signal == SIGTERM);
  CHECK(t.finished());
  CHECK(t.pid() == -1);
  ChildProcess k = ChildProcess::fork([](int fd) {
    std::signal(SIGINT, SIG_IGN);
    std::signal(SIGTERM, SIG_IGN);
    [[maybe_unused]] const ssize_t w = ::write(fd, "ready", 5);
    for (;;) ::pause();
    return 0;
  });
  while (k.result().empty()) REQUIRE_FALSE(k.poll(0.05));  // its handlers are in place
  k.signal(SIGINT);
  CHECK_FALSE(k.poll(0.1));  // ignored
  CHECK(k.kill().signal == SIGKILL);
  // A child the destructor meets still running is killed, not left behind.
  pid_t orphan = -1;
  {
    ChildProcess d = ChildProcess::spawn({"sleep", "100"});
    orphan = d.pid();
  }
  CHECK(goes(orphan));
}

TEST_CASE("process: capture never blocks the child, and keeps capture_limit bytes") {
  // 4 MiB through the pipe (its buffer is 64 KiB): drained while waiting.
  const ProcessResult big = run_process({"head", "-c", "4194304", "/dev/zero"});
  CHECK(big.exit.success());
  CHECK(big.out.size() == 4194304u);
  ChildOptions limited = capture_both();
  limited.capture_limit = 1000;
  const ProcessResult cut = run_process({"head", "-c", "100000", "/dev/zero"}, limited);
  CHECK(cut.exit.success());  // it wrote everything; only 1000 bytes were kept
  CHECK(cut.out.size() == 1000u);
}

TEST_CASE("process: a long-lived child read for its first line, then its pipe closed") {
  ChildOptions o;
  o.out = ChildStream::capture;
  ChildProcess c = ChildProcess::spawn({"sh", "-c", "echo ready; sleep 100"}, o);
  while (c.out().find('\n') == std::string::npos) REQUIRE_FALSE(c.poll(0.05));
  CHECK(c.out() == "ready\n");
  c.close_pipes();
  CHECK_FALSE(c.poll());
  CHECK(c.terminate(5.0).signal == SIGTERM);
}

TEST_CASE("process: a forked body's result, exit code, crash and timeout") {
  ChildProcess ok = ChildProcess::fork([](int fd) {
    const std::string text = "found 3 components";
    return ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size()) ? 0 : 1;
  });
  CHECK(ok.wait().success());
  CHECK(ok.result() == "found 3 components");
  CHECK(ok.take_result() == "found 3 components");
  CHECK(ok.result().empty());

  ChildProcess code = ChildProcess::fork([](int) { return 5; });
  CHECK(code.wait().exit_code == 5);
  ChildProcess threw = ChildProcess::fork([](int) -> int { throw std::runtime_error("escaped"); });
  CHECK(threw.wait().exit_code == 70);
  ChildProcess crashed = ChildProcess::fork([](int) {
    std::signal(SIGABRT, SIG_DFL);  // the body is a copy of this process: doctest's handler too
    const rlimit no_core{0, 0};
    ::setrlimit(RLIMIT_CORE, &no_core);
    std::raise(SIGABRT);
    return 0;
  });
  CHECK(signal_name(crashed.wait().signal) == "SIGABRT");

  ChildOptions o;
  o.timeout_s = 0.2;
  ChildProcess hung = ChildProcess::fork(
      [](int) {
        for (;;) ::pause();
        return 0;
      },
      o);
  CHECK(hung.wait().timed_out);

  // Its stderr captured, its stdout elsewhere: the load probe's arrangement.
  ChildOptions probe;
  probe.out = ChildStream::null;
  probe.err = ChildStream::capture;
  ChildProcess said = ChildProcess::fork(
      [](int) {
        std::fputs("to nowhere\n", stdout);
        std::fputs("dlopen: bad ELF\n", stderr);
        std::fflush(nullptr);
        return 2;
      },
      probe);
  CHECK(said.wait().exit_code == 2);
  CHECK(said.err() == "dlopen: bad ELF\n");
  CHECK(said.out().empty());
}

namespace {
int g_exit_handler_ran = 0;
}  // namespace

TEST_CASE("process: ForkExit::normal runs the exit handlers, immediate does not") {
  for (const ForkExit how : {ForkExit::normal, ForkExit::immediate}) {
    ChildProcess c = ChildProcess::fork(
        [](int fd) {
          static int result_fd = fd;  // for the handler, which takes no argument
          std::atexit([] {
            g_exit_handler_ran = 1;
            [[maybe_unused]] const ssize_t w = ::write(result_fd, "atexit", 6);
          });
          return 0;
        },
        {}, how);
    CHECK(c.wait().success());
    CHECK(c.result() == (how == ForkExit::normal ? "atexit" : ""));
  }
  CHECK(g_exit_handler_ran == 0);  // that was the children's, not this process's
}

TEST_CASE("process: a child dies with its parent") {
  // A middle process starts a grandchild, reports its pid, and dies: the
  // grandchild goes with it instead of living on under init.
  ChildProcess middle = ChildProcess::fork([](int fd) {
    ChildProcess grandchild = ChildProcess::spawn({"sleep", "100"});
    const std::string pid = std::to_string(grandchild.pid());
    [[maybe_unused]] const ssize_t w = ::write(fd, pid.data(), pid.size());
    ::_exit(0);  // no destructor: only the kernel's PR_SET_PDEATHSIG can end the grandchild
    return 0;
  });
  CHECK(middle.wait().success());
  const pid_t grandchild = std::atoi(middle.result().c_str());
  REQUIRE(grandchild > 0);
  CHECK(goes(grandchild));
}
