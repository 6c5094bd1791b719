// Nothing lost, nothing hung: a sweep or a merge that cannot write says so
// (exit 1, "error: cannot write PATH: reason") and stays resumable; merge
// never writes over an input and refuses or reports what it cannot trust;
// special files as study files or results.csv are refused, not waited on;
// --shard and --jobs are parsed strictly; case ids do not collide.
#include "sweep/results_table.hpp"
#include "sweep/study.hpp"
#include "sweep_support.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include <sys/stat.h>

using namespace sweeptest;
using softservo::host::read_results_csv;
using softservo::testing::run_argv;
using softservo::testing::run_command;
namespace fs = std::filesystem;

namespace {

// A two-case study of the linear pipeline (well under a second a case).
std::string small_study(const std::string& name) {
  return write_study(name, R"([study]
seeds = [1, 2]
[[groups]]
name = "lin"
pipeline = ")" + linear_pipeline() +
                               R"("
)");
}

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

}  // namespace

TEST_CASE("a sweep that cannot write exits 1 naming the file, and the same command resumes it") {
  const std::string study = small_study("full-disk");
  const std::string out = work_dir("full-disk") + "/out";
  fs::remove_all(out);
  fs::create_directories(out);
  SUBCASE("summary.md on a full disk (/dev/full)") {
    // The summary is written to summary.md.partial first: a link of that
    // name to /dev/full is a disk that fills at the last output.
    fs::create_symlink("/dev/full", out + "/summary.md.partial");
    auto r = run_command(host() + " sweep " + study + " --out " + out + " --jobs 2 2>&1");
    INFO(r.output);
    CHECK(r.exit_code == 1);
    CHECK(r.output.find("error: cannot write " + out + "/summary.md: No space left on device") != std::string::npos);
    CHECK(read_results_csv(out + "/results.csv").rows.size() == 2);  // what was written is whole
    fs::remove(out + "/summary.md.partial");
    auto again = run_command(host() + " sweep " + study + " --out " + out + " 2>&1");
    INFO(again.output);
    CHECK(again.exit_code == 0);
    CHECK(again.output.find("(0 run, 2 already done)") != std::string::npos);
  }
  SUBCASE("the cases' logs past a file-size limit (ulimit -f)") {
    auto r = run_command("ulimit -f 40 && " + host() + " sweep " + study + " --out " + out + " --jobs 2 2>&1");
    INFO(r.output);
    CHECK(r.exit_code == 1);
    CHECK(r.output.find("cannot write") != std::string::npos);
    CHECK(r.output.find("File too large") != std::string::npos);
    auto again = run_command(host() + " sweep " + study + " --out " + out + " 2>&1");
    INFO(again.output);
    CHECK(again.exit_code == 0);
    CHECK(again.output.find("(2 run, 0 already done)") != std::string::npos);  // none was taken as done
  }
}

TEST_CASE("merge refuses an --out that is, holds or lies inside an input, and checks what it reads") {
  // A rerun starts from nothing: the merges' outputs of an earlier run would be refused as earlier studies.
  fs::remove_all(work_dir("merge-checks"));
  const std::string study = small_study("merge-checks");
  const std::string base = work_dir("merge-checks");
  const std::string a = base + "/a", b = base + "/b";
  for (const auto& [dir, shard] : {std::pair{a, "1/2"}, std::pair{b, "2/2"}}) {
    fs::remove_all(dir);
    auto r = run_command(host() + " sweep " + study + " --out " + dir + " --shard " + shard + " 2>&1");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
  }
  SUBCASE("--out an input, inside one, or holding one: refused, the input untouched") {
    for (const std::string& out : {a, a + "/", base + "/./a", a + "/cases", base}) {
      auto r = run_command(host() + " sweep merge " + a + " " + b + " --out " + out + " --force 2>&1");
      INFO(out, r.output);
      CHECK(r.exit_code == 2);
      CHECK(first_line(r.output).find("the merge would replace what it reads") != std::string::npos);
      CHECK(fs::exists(a + "/study.json"));
      CHECK(read_results_csv(a + "/results.csv").rows.size() == 1);
    }
  }
  SUBCASE("a results.csv cut in its last row is refused, naming the shard") {
    std::string text = read_text(b + "/results.csv");
    std::ofstream(b + "/results.csv", std::ios::trunc) << text.substr(0, text.size() - 20);
    auto r = run_command(host() + " sweep merge " + a + " " + b + " --out " + base + "/m1 2>&1");
    INFO(r.output);
    CHECK(r.exit_code == 2);
    CHECK(first_line(r.output).find(b + "/results.csv:") != std::string::npos);
  }
  SUBCASE("a results.csv of the header alone is reported incomplete, naming the shard") {
    std::string text = read_text(b + "/results.csv");
    std::ofstream(b + "/results.csv", std::ios::trunc) << text.substr(0, text.find('\n') + 1);
    auto r = run_command(host() + " sweep merge " + a + " " + b + " --out " + base + "/m2 2>&1");
    INFO(r.output);
    CHECK(r.exit_code == 1);
    CHECK(r.output.find("warning: " + b + " is incomplete: 0 of its 1 cases") != std::string::npos);
  }
  SUBCASE("a shard of another study is refused") {
    std::string info = read_text(b + "/study.json");
    const std::string name = "\"name\": \"study\"";
    REQUIRE(info.find(name) != std::string::npos);
    info.replace(info.find(name), name.size(), "\"name\": \"other\"");
    std::ofstream(b + "/study.json", std::ios::trunc) << info;
    auto r = run_command(host() + " sweep merge " + a + " " + b + " --out " + base + "/m3 2>&1");
    INFO(r.output);
    CHECK(r.exit_code == 2);
    CHECK(first_line(r.output).find("not shards of one study") != std::string::npos);
  }
  SUBCASE("a FIFO as a shard's results.csv is refused at once") {
    fs::remove(b + "/results.csv");
    REQUIRE(::mkfifo((b + "/results.csv").c_str(), 0644) == 0);
    auto r = run_argv({"/bin/sh", "-c", host() + " sweep merge " + a + " " + b + " --out " + base + "/m4 2>&1"}, 30);
    INFO(r.output);
    CHECK(r.exit_code == 2);
    CHECK(first_line(r.output).find("not a regular file") != std::string::npos);
  }
  SUBCASE("a merge into a full disk exits 1 naming the file") {
    fs::remove_all(base + "/m5");
    fs::create_directories(base + "/m5");
    fs::create_symlink("/dev/full", base + "/m5/results.csv.partial");
    auto r = run_command(host() + " sweep merge " + a + " " + b + " --out " + base + "/m5 2>&1");
    INFO(r.output);
    CHECK(r.exit_code == 1);
    CHECK(first_line(r.output) == "error: cannot write " + base + "/m5/results.csv: No space left on device");
  }
}

TEST_CASE("sweep: special files as the study file, strict --shard and --jobs") {
  const std::string study = small_study("strict");
  const std::string out = work_dir("strict") + "/out";
  const std::string fifo = work_dir("strict") + "/fifo.toml";
  fs::remove(fifo);
  REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
  for (const std::string& file : {fifo, std::string("/dev/zero"), std::string("/dev/urandom"), work_dir("strict")}) {
    auto r = run_argv({host(), "sweep", file, "--out", out, "--dry-run"}, 30);
    INFO(file, r.output);
    CHECK(r.exit_code == 2);
    CHECK(first_line(r.output).find("cannot read the study file: it is ") != std::string::npos);
  }
  for (const char* bad : {" 1/2", "+1/2", "", "1/2 ", "0/2", "3/2", "1/0", "1/2/3", "0x1/2"}) {
    auto r = run_argv({host(), "sweep", study, "--out", out, "--dry-run", "--shard", bad});
    INFO("--shard '" << bad << "': " << r.output);
    CHECK(r.exit_code == 2);
    CHECK(first_line(r.output) ==
          "error: --shard '" + std::string(bad) + "': expected I/N with 1 <= I <= N, e.g. --shard 2/8");
  }
  for (const char* bad : {"0x10", "", " 1", "+1", "0", "-1", "4097", "1.5", "2k"}) {
    auto r = run_argv({host(), "sweep", study, "--out", out, "--dry-run", "--jobs", bad});
    INFO("--jobs '" << bad << "': " << r.output);
    CHECK(r.exit_code == 2);
    CHECK(first_line(r.output).rfind("error: --jobs '" + std::string(bad) + "': expected a whole number", 0) == 0);
  }
  for (const char* good : {"1", "16", "4096"}) {
    auto r = run_argv({host(), "sweep", study, "--out", out, "--dry-run", "--jobs", good, "--shard", "2/2"});
    INFO(r.output);
    CHECK(r.exit_code == 0);
  }
}

TEST_CASE("case ids: seeds 10956 and 33753 of one group, and 100 000 seeds, give distinct ids") {
  const std::string colliding = write_study("ids", R"([study]
seeds = [10956, 33753]
[[groups]]
name = "lin"
pipeline = ")" + linear_pipeline() + R"("
)");
  // Their first 32 bits are equal: 8 hex digits made them one case.
  const auto s = softservo::host::load_study(colliding);
  REQUIRE(s.cases.size() == 2);
  CHECK(s.cases[0].id != s.cases[1].id);
  CHECK(s.cases[0].id.substr(0, 12) == s.cases[1].id.substr(0, 12));
  auto r = run_argv({host(), "sweep", colliding, "--out", work_dir("ids") + "/out", "--dry-run"});
  INFO(r.output);
  CHECK(r.exit_code == 0);

  std::string seeds;
  for (int i = 0; i < 100000; ++i) seeds += (i ? "," : "") + std::to_string(i);
  const std::string many = write_study("ids-many", "[study]\nseeds = [" + seeds + "]\n[[groups]]\nname = \"lin\"\n" +
                                                       "pipeline = \"" + linear_pipeline() + "\"\n");
  const auto big = softservo::host::load_study(many);
  CHECK(big.cases.size() == 100000);
  std::set<std::string> ids;
  for (const auto& c : big.cases) ids.insert(c.id);
  CHECK(ids.size() == 100000);
}

namespace {

// `sweep --dry-run` of a one-group study whose grid is `count` axes of 5
// values: exit code 2, and the first line after the study's "file:1:1: ".
std::string grid_study_refusal(const std::string& name, int count) {
  std::string axes;
  for (int i = 0; i < count; ++i)
    axes += (i ? ", " : "") + std::string("\"a") + std::to_string(i) + "\" = [1, 2, 3, 4, 5]";
  const std::string study = write_study(
      name, "[[groups]]\nname = \"lin\"\npipeline = \"" + linear_pipeline() + "\"\naxes = { " + axes + " }\n");
  auto r = run_argv({host(), "sweep", study, "--out", work_dir(name) + "/out", "--dry-run"}, 60);
  INFO(r.output);
  CHECK(r.exit_code == 2);
  const std::string prefix = "error: " + study + ":1:1: ";
  const std::string line = first_line(r.output);
  REQUIRE(line.rfind(prefix, 0) == 0);
  return line.substr(prefix.size());
}

}  // namespace

TEST_CASE("a study's size is checked before it is expanded") {
  CHECK(grid_study_refusal("huge", 10) ==
        "the study asks for more than 1000000 cases (group 'lin' alone for 9765625): "
        "split it into several studies, or vary fewer values at once");
}

TEST_CASE("a study's varied values are counted before it is expanded") {
  // 8 axes of 5 values: 390 625 cases, under the case limit, but 3 125 000
  // values; expanded, that was 1.2 GB and 10 s (a libFuzzer timeout) before
  // the first case was even checked.
  CHECK(grid_study_refusal("many_values", 8) ==
        "the study asks for more than 1000000 varied values (group 'lin' alone for 3125000): "
        "split it into several studies, or vary fewer values at once");
}
