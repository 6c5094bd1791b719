// Drawing with gnuplot (report/gnuplot.hpp): when gnuplot fails, the error's
// first line says why — gnuplot's own words, or the system's — so that a
// user who reads one line (a sweep's case log, a terminal) knows the cause.
#include "report/gnuplot.hpp"
#include "softservo/error.hpp"
#include "test_support.hpp"

#include <doctest/doctest.h>

#include <sys/resource.h>

#include <filesystem>
#include <string>

using namespace softservo;
using namespace softservo::host;

namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(SOFTSERVO_BINARY_DIR) / "test-runs" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// What run_gnuplot threw, or "" when it did not.
std::string failure_of(const std::string& script, const fs::path& dir) {
  try {
    run_gnuplot(script, (dir / "figure.gp").string(), (dir / "figure.png").string());
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("gnuplot's own reason for failing is on the error's first line") {
  const fs::path dir = fresh_dir("gnuplot-fails");
  const std::string what =
      failure_of(png_header(64, 48, (dir / "figure.png").string()) + "set nosuchoption\nplot sin(x)\n", dir);
  REQUIRE(!what.empty());
  CHECK(what.find('\n') == std::string::npos);
  const std::string first = what.substr(0, what.find('\n'));
  CHECK_MESSAGE(first.find("gnuplot failed on " + (dir / "figure.gp").string()) == 0, what);
  // gnuplot says which line and what is wrong with it; both are on the first line.
  CHECK_MESSAGE(first.find("line") != std::string::npos, what);
  CHECK_MESSAGE(first.find("nosuchoption") != std::string::npos, what);
}

TEST_CASE("with no file descriptor left, the system's reason is on the error's first line") {
  const fs::path dir = fresh_dir("gnuplot-no-descriptors");
  rlimit old{};
  REQUIRE(::getrlimit(RLIMIT_NOFILE, &old) == 0);
  // The descriptors open now, and one more: the script is written, the
  // pipes to gnuplot cannot be made.
  long open = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator("/proc/self/fd")) ++open;
  rlimit low = old;
  low.rlim_cur = static_cast<rlim_t>(open + 1);
  REQUIRE(::setrlimit(RLIMIT_NOFILE, &low) == 0);
  const std::string what = failure_of(png_header(64, 48, (dir / "figure.png").string()) + "plot sin(x)\n", dir);
  ::setrlimit(RLIMIT_NOFILE, &old);
  REQUIRE(!what.empty());
  const std::string first = what.substr(0, what.find('\n'));
  CHECK_MESSAGE(first.find("Too many open files") != std::string::npos, what);
}
