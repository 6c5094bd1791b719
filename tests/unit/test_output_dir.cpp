// An output directory that holds an earlier output: a
// second run into the same --out silently overwrote the first and left its
// stale files. Now it is refused unless --force, and --force removes only
// softservo's own files.
#include "test_support.hpp"
#include "util/output_dir.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

using namespace softservo::testing;
namespace fs = std::filesystem;
using softservo::host::prepare_output_dir;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(SOFTSERVO_BINARY_DIR) / "test-runs" / "output-dir" / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

void touch(const fs::path& p) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << "x\n";
}

// The first line of a command's output.
std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }

}  // namespace

TEST_CASE("output dir: a missing or run-free directory is used as it is") {
  const fs::path d = fresh_dir("unit-new");
  prepare_output_dir(d.string(), softservo::host::run_layout(), false);
  CHECK(fs::is_directory(d));
  touch(d / "output.txt");  // a sweep case's console, written before its run starts
  fs::create_directories(d / "config.toml.d");
  CHECK_NOTHROW(prepare_output_dir(d.string(), softservo::host::run_layout(), false));
  CHECK(fs::exists(d / "output.txt"));
}

TEST_CASE("output dir: an earlier run is refused without --force and removed file by file with it") {
  const fs::path d = fresh_dir("unit-earlier");
  for (const char* f : {"config.toml", "log.csv", "summary.json", "first.png", "report/report.md", "report/a.png"})
    touch(d / f);
  // A report's figure is its own by the report's manifest, not by its name.
  softservo::host::record_output((d / "report" / "a.png").string());
  try {
    prepare_output_dir(d.string(), softservo::host::run_layout(), false);
    FAIL("an earlier run was not refused");
  } catch (const softservo::Error& e) {
    const std::string what = e.what();
    CHECK(what.find(d.string() + " holds an earlier run (config.toml") == 0);
    CHECK(what.find("--force replaces it") != std::string::npos);
    CHECK(what.find('\n') == std::string::npos);
  }
  CHECK(fs::exists(d / "log.csv"));
  prepare_output_dir(d.string(), softservo::host::run_layout(), true);
  CHECK(fs::is_directory(d));
  CHECK(fs::is_empty(d));
}

TEST_CASE("output dir: --force never removes a file softservo did not write") {
  const fs::path d = fresh_dir("unit-foreign");
  touch(d / "log.csv");
  touch(d / "notes.txt");
  touch(d / "report" / "mine.txt");
  for (const bool force : {false, true}) {
    CAPTURE(force);
    try {
      prepare_output_dir(d.string(), softservo::host::run_layout(), force);
      FAIL("a directory with foreign files was emptied");
    } catch (const softservo::Error& e) {
      const std::string what = e.what();
      CHECK(what.find("files softservo did not write (notes.txt, report/mine.txt)") != std::string::npos);
    }
  }
  CHECK(fs::exists(d / "log.csv"));
  CHECK(fs::exists(d / "notes.txt"));
  // A FIFO or a link to a device under an own name is not softservo's file either.
  const fs::path l = fresh_dir("unit-link");
  fs::create_directories(l);
  fs::create_symlink("/dev/null", l / "log.csv");
  CHECK_NOTHROW(prepare_output_dir(l.string(), softservo::host::run_layout(), true));
  CHECK(fs::is_symlink(l / "log.csv"));
}

TEST_CASE("output dir: a file a pattern names is own only when the manifest lists it") {
  using softservo::host::record_output;
  using softservo::host::report_layout;
  using softservo::host::study_layout;
  for (const auto* layout : {&report_layout(), &study_layout()}) {
    const fs::path d = fresh_dir("manifest-" + layout->what);
    const std::string figure = layout == &report_layout() ? "errors.png" : "axis_gain.png";
    const std::string users = layout == &report_layout() ? "holiday.png" : "axis_notes.png";
    touch(d / (layout == &report_layout() ? "report.md" : "results.csv"));
    record_output((d / figure).string());
    touch(d / figure);
    touch(d / users);  // the user's, though the pattern matches it
    CAPTURE(layout->what);
    const auto c = softservo::host::inspect_output_dir(d.string(), *layout);
    CHECK(std::find(c.own.begin(), c.own.end(), figure) != c.own.end());
    CHECK(std::find(c.foreign.begin(), c.foreign.end(), users) != c.foreign.end());
    try {
      prepare_output_dir(d.string(), *layout, true);
      FAIL("a file softservo did not write was not refused");
    } catch (const softservo::Error& e) {
      CHECK(std::string(e.what()).find("files softservo did not write (" + users + ")") != std::string::npos);
    }
    CHECK(fs::exists(d / users));
    CHECK(fs::exists(d / figure));
    fs::remove(d / users);
    prepare_output_dir(d.string(), *layout, true);
    CHECK(fs::is_empty(d));  // the figures, the fixed names and the manifest itself
  }
  // A recording's frames have the recorder's fixed form.
  const fs::path r = fresh_dir("manifest-recording");
  for (const char* f : {"index.csv", "frame_000000.png", "frame_000001.png"}) touch(r / f);
  touch(r / "frame_mine.png");
  const auto c = softservo::host::inspect_output_dir(r.string(), softservo::host::recording_layout());
  CHECK(c.own.size() == 3);
  CHECK(c.foreign == std::vector<std::string>{"frame_mine.png"});
}

TEST_CASE("softservo report --force never removes a .png it did not write") {
  const std::string cfg = source_path("configs/linear_point_2dof.toml");
  const fs::path out = fresh_dir("cli-report-foreign");
  REQUIRE(run_command(host_binary() + " run " + cfg + " --quiet --out " + out.string()).exit_code == 0);
  const std::string report = host_binary() + " report " + out.string();
  REQUIRE(run_command(report).exit_code == 0);
  touch(out / "report" / "photo.png");
  const auto refused = run_command(report + " --force");
  CHECK(refused.exit_code == 2);
  CHECK(first_line(refused.output).find("files softservo did not write (photo.png)") != std::string::npos);
  CHECK(fs::exists(out / "report" / "photo.png"));
  CHECK(fs::exists(out / "report" / "report.md"));
  fs::remove(out / "report" / "photo.png");
  CHECK(run_command(report + " --force").exit_code == 0);
}

TEST_CASE("output dir: a path that is a file is refused") {
  const fs::path d = fresh_dir("unit-file");
  touch(d);
  CHECK_THROWS_WITH_AS(prepare_output_dir(d.string(), softservo::host::run_layout(), true),
                       doctest::Contains("is not a directory"), softservo::Error);
}

TEST_CASE("softservo run into an earlier run: exit 2 and one error line; --force replaces it without stale files") {
  const std::string cfg = source_path("configs/linear_point_2dof.toml");
  const fs::path out = fresh_dir("cli-run");
  const std::string run = host_binary() + " run " + cfg + " --quiet --out " + out.string();
  REQUIRE(run_command(run + " --snapshot").exit_code == 0);
  REQUIRE(fs::exists(out / "first.png"));
  const auto refused = run_command(run);
  CHECK(refused.exit_code == 2);
  CHECK(first_line(refused.output) == "error: " + out.string() +
                                          " holds an earlier run (config.toml, first.png, last.png, log.csv, "
                                          "summary.json); --force replaces it, or choose another directory");
  CHECK(refused.output.find("converged") == std::string::npos);
  const auto forced = run_command(run + " --force --set task.duration=0.5");
  CHECK(forced.exit_code == 1);  // ran, did not converge in 0.5 s
  CHECK(fs::exists(out / "summary.json"));
  CHECK(!fs::exists(out / "first.png"));  // the earlier run's snapshot is not left behind
}

TEST_CASE("softservo report refuses an earlier report unless --force; run --force replaces report/ too") {
  const std::string cfg = source_path("configs/linear_point_2dof.toml");
  const fs::path out = fresh_dir("cli-report");
  REQUIRE(run_command(host_binary() + " run " + cfg + " --quiet --out " + out.string()).exit_code == 0);
  const std::string report = host_binary() + " report " + out.string();
  REQUIRE(run_command(report).exit_code == 0);
  const auto refused = run_command(report);
  CHECK(refused.exit_code == 2);
  CHECK(first_line(refused.output).find("error: " + out.string() + "/report holds an earlier report (") == 0);
  CHECK(run_command(report + " --force").exit_code == 0);
  CHECK(fs::exists(out / "report" / "report.md"));
  // The run itself, report/ included, is replaced by --force.
  CHECK(run_command(host_binary() + " run " + cfg + " --quiet --force --out " + out.string()).exit_code == 0);
  CHECK(!fs::exists(out / "report"));
}
