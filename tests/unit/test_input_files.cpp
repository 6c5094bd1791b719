// Inputs are regular files of sane size: a directory, a FIFO, /dev/zero,
// /dev/urandom or a 2 GB sparse file as the pipeline file is refused at
// once with one line saying what it is — by validate, run and identify
// alike — instead of blocking forever or growing without bound. And a
// file-size limit (`ulimit -f`) is a write error, not SIGXFSZ.
#include "../text_file.hpp"
#include "test_support.hpp"
#include "util/checked_file.hpp"

#include <doctest/doctest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

using softservo::testing::host_binary;
using softservo::testing::read_text;
using softservo::testing::run_argv;
using softservo::testing::run_command;
using softservo::testing::source_path;
namespace fs = std::filesystem;

namespace {

fs::path work(const std::string& name) {
  const fs::path d = fs::path(SOFTSERVO_BINARY_DIR) / "test-runs" / "input-files" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }

}  // namespace

TEST_CASE("a pipeline file that is not a regular file of sane size is refused by validate, run and identify") {
  const fs::path d = work("special");
  const fs::path fifo = d / "fifo.toml", sparse = d / "sparse.toml";
  REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
  { std::ofstream(sparse) << "[task]\n"; }
  fs::resize_file(sparse, std::uintmax_t{2} << 30);  // sparse: costs no disk
  const std::vector<std::pair<std::string, std::string>> files{
      {d.string(), "it is a directory, not a pipeline file"},
      {fifo.string(), "it is a FIFO, not a pipeline file"},
      {"/dev/zero", "it is a character device, not a pipeline file"},
      {"/dev/urandom", "it is a character device, not a pipeline file"},
      {sparse.string(), "2147483648 bytes, more than the 16 MiB a pipeline file may have"}};
  for (const auto& [file, why] : files)
    for (const std::vector<std::string>& cmd :
         {std::vector<std::string>{"validate", file},
          std::vector<std::string>{"run", file, "--out", (d / "o").string()},
          std::vector<std::string>{"identify", file, "--out", (d / "id.toml").string()}}) {
      std::vector<std::string> argv{host_binary()};
      argv.insert(argv.end(), cmd.begin(), cmd.end());
      const auto r = run_argv(argv, 30);
      INFO(cmd[0], " ", file, ": ", r.output);
      CHECK(!r.exit.timed_out);
      CHECK(r.exit_code == 2);
      CHECK(first_line(r.output) == "error: " + file + ": cannot read the pipeline file: " + why);
    }
}

TEST_CASE("read_regular_file: the cap, and a file of exactly the cap") {
  const fs::path d = work("cap");
  std::ofstream(d / "a") << std::string(1000, 'x');
  CHECK(softservo::host::read_regular_file((d / "a").string(), 1000, "a test file").size() == 1000);
  CHECK_THROWS_WITH(softservo::host::read_regular_file((d / "a").string(), 999, "a test file"),
                    doctest::Contains("1000 bytes, more than the 0 MiB a test file may have"));
  CHECK_THROWS_WITH(softservo::host::read_regular_file((d / "missing").string(), 999, "a test file"),
                    doctest::Contains("No such file or directory"));
}

TEST_CASE("run under a file-size limit: exit 1, the reason first, the summary complete") {
  const fs::path d = work("ulimit");
  const std::string out = (d / "run").string();
  // 40 blocks: the log is cut at 20 or 40 KB (the shell's block size), its
  // summary is a few hundred bytes.
  const auto r = run_command("ulimit -f 40 && " + host_binary() + " run " +
                             source_path("configs/linear_point_2dof.toml") + " --quiet --out " + out);
  INFO(r.output);
  CHECK(r.exit.signal == 0);  // not SIGXFSZ
  CHECK(r.exit_code == 1);
  CHECK(first_line(r.output).rfind("error: cannot write " + out + "/log.csv: File too large", 0) == 0);
  const auto summary = nlohmann::json::parse(read_text(out + "/summary.json"));
  const std::string reason = summary["stop_reason"].get<std::string>();
  CHECK(reason.find("fault: cannot write") == 0);
  CHECK(summary["robots_stopped"] == true);
}
