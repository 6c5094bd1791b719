// The loader's two rules (docs/architecture.md §3): the descriptor is checked before any
// plugin code runs, and nothing a plugin does at load time takes the host down.
#include "plugin/elf_descriptor.hpp"
#include "plugin/registry.hpp"
#include "softservo/feature.hpp"
#include "test_support.hpp"
#include "util/suggest.hpp"

#include <doctest/doctest.h>

#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

using namespace softservo;
using namespace softservo::host;

namespace {
std::string test_plugin(const std::string& name) { return std::string(SOFTSERVO_TEST_PLUGIN_DIR) + "/" + name + ".so"; }
}  // namespace

TEST_CASE("a good plugin loads, lists its component and makes it") {
  Registry r;
  CHECK_FALSE(r.add_library(test_plugin("good_plugin")));
  const auto& c = r.get("test_echo", Kind::Feature);
  CHECK(c.info.version == "1.2.3");
  CHECK(std::string(c.descriptor.library) == "good_plugin");
  Context ctx;
  auto f = r.create_as<Feature>(c, ctx);
  CHECK(f->dimension() == 2);
}

TEST_CASE("objects keep their library loaded after the registry is gone") {
  std::shared_ptr<Feature> f;
  {
    Registry r;
    REQUIRE_FALSE(r.add_library(test_plugin("good_plugin")));
    f = r.create_as<Feature>(r.get("test_echo"), Context{});
  }
  Vector s(2), eta(2);
  s << 3, 4;
  Matrix J(2, 2);
  f->eval(s, eta, J);  // would crash if the code had been unloaded
  CHECK(eta(1) == 4.0);
}

TEST_CASE("each broken library is refused with its own one-line reason, and the host lives on") {
  Registry r;
  struct Case {
    const char* file;
    const char* reason;
  };
  const Case cases[] = {
      {"wrong_abi_plugin", "ABI mismatch: plugin has ABI major 99 (SDK 99.0.0), host has ABI major 1"},
      {"wrong_eigen_heap_plugin", "Eigen heap mismatch: plugin allocates Eigen storage "},
      {"not_a_plugin", "not a softservo plugin (no 'softservo_abi' descriptor section)"},
      {"throwing_list_plugin", "listing its components threw: cannot describe myself"},
      {"missing_symbol_plugin", "cannot load: "},
      {"incomplete_descriptor_plugin", "descriptor is incomplete: no SDK version"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.file);
    auto failure = r.add_library(test_plugin(c.file));
    REQUIRE(failure);
    CHECK(failure->reason.find(c.reason) == 0);
    CHECK(failure->message().find('\n') == std::string::npos);
    CHECK(failure->message().find(c.file) != std::string::npos);
  }
  // Loads, lists and works, then crashes in a static destructor at exit.
  auto at_exit = r.add_library(test_plugin("crashing_at_exit_plugin"));
  REQUIRE(at_exit);
  // (SIGSEGV; SIGABRT under AddressSanitizer, which turns the fault into an abort)
  CHECK(at_exit->reason.find("crashed at exit (SIG") == 0);
  auto missing = r.add_library(test_plugin("no_such_library"));
  REQUIRE(missing);
  CHECK(missing->reason == "no such file");
  auto not_elf = r.add_library(softservo::testing::source_path("CMakeLists.txt"));
  REQUIRE(not_elf);
  CHECK(not_elf->reason == "not a shared library (no ELF header)");
  CHECK(r.components().empty());
  // And a good library still loads after all that.
  CHECK_FALSE(r.add_library(test_plugin("good_plugin")));
}

TEST_CASE("a factory that throws is reported by component and library") {
  Registry r;
  REQUIRE_FALSE(r.add_library(test_plugin("throwing_factory_plugin")));
  const auto& c = r.get("test_exploding");
  try {
    r.create(c, Context{});
    FAIL("no exception");
  } catch (const PluginError& e) {
    const std::string msg = e.what();
    CHECK(msg.find("test_exploding") == 0);
    CHECK(msg.find("throwing_factory_plugin.so") != std::string::npos);
    CHECK(msg.find("construction failed: boom in the constructor") != std::string::npos);
  }
}

TEST_CASE("unknown names get a did-you-mean, wrong kinds say what they are") {
  Registry r;
  REQUIRE_FALSE(r.add_library(test_plugin("good_plugin")));
  CHECK_THROWS_WITH_AS(r.get("test_ecko", Kind::Feature),
                       doctest::Contains("unknown feature 'test_ecko'; did you mean 'test_echo'?"), PluginError);
  CHECK_THROWS_WITH_AS(r.get("test_echo", Kind::Robot), doctest::Contains("'test_echo' is a feature, not a robot"),
                       PluginError);
  CHECK_THROWS_WITH_AS(r.get("test_echo", Kind::Estimator),
                       doctest::Contains("'test_echo' is a feature, not an estimator"), PluginError);
  CHECK(with_article("observer") == "an observer");
  CHECK(with_article("camera") == "a camera");
}

TEST_CASE("the descriptor is read from the file without loading it") {
  auto d = read_descriptor(test_plugin("wrong_abi_plugin"));
  REQUIRE(std::holds_alternative<PluginDescriptor>(d));
  CHECK(std::get<PluginDescriptor>(d).abi_major == 99);
  // The library has a static constructor that traps: had it been loaded,
  // this process would have died before reaching this line.
  CHECK(check_descriptor(std::get<PluginDescriptor>(d)).find("ABI mismatch") == 0);
}

// Rule 3: a library is scanned in a child and loaded into the host only when
// one of its components is asked for.
TEST_CASE("a registry loads a library only when one of its components is asked for") {
  Registry r;
  r.add_directory(SOFTSERVO_PLUGIN_DIR);
  for (const auto& f : r.failures()) FAIL_CHECK(f.message());
  CHECK(r.loaded_libraries().empty());
  // The wrong kind is answered from the index, with nothing loaded.
  CHECK_THROWS_WITH_AS(r.get("point", Kind::Robot), doctest::Contains("'point' is a feature, not a robot"),
                       PluginError);
  CHECK_THROWS_WITH_AS(r.get("pont", Kind::Feature), doctest::Contains("did you mean 'point'?"), PluginError);
  CHECK(r.loaded_libraries().empty());
  const auto& point = r.get("point", Kind::Feature);
  REQUIRE(r.loaded_libraries().size() == 1);
  CHECK(r.loaded_libraries()[0] == point.library_path);
  CHECK(std::filesystem::path(point.library_path).filename() == "softservo_features.so");
  CHECK(&r.get("point") == &point);  // a second lookup neither reloads nor moves it
  r.get("broyden", Kind::Estimator);
  CHECK(r.loaded_libraries().size() == 2);
  CHECK(&r.get("point") == &point);  // what get() returned stays put as others load
  // A listing loads them all.
  const std::size_t listed = r.components().size();
  CHECK(listed > 10);
  CHECK(r.loaded_libraries().size() > 2);
}

TEST_CASE("the host process loads only the libraries its pipeline uses, also from the cached scan") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(SOFTSERVO_BINARY_DIR) / "test-runs" / "lazy-loading";
  fs::remove_all(dir);
  fs::create_directories(dir / "plugins");
  // A fresh copy: a new path for the scan cache, which lives in the test's own cache directory.
  fs::copy_file(test_plugin("announcing_plugin"), dir / "plugins" / "announcing_plugin.so");
  const fs::path log = dir / "loads.log";
  const std::string env = "XDG_CACHE_HOME=" + (dir / "cache").string() + " SOFTSERVO_TEST_LOAD_LOG=" + log.string() +
                          " SOFTSERVO_PLUGIN_PROBE=on ";
  auto loads = [&] {
    std::ifstream in(log);
    int lines = 0;
    for (std::string row; std::getline(in, row);) ++lines;
    return lines;
  };
  const std::string config = softservo::testing::source_path("configs/linear_point_2dof.toml");
  const std::string validate =
      env + softservo::testing::host_binary() + " validate " + config + " --plugin-path " + (dir / "plugins").string();
  auto r = softservo::testing::run_command(validate);
  CHECK_MESSAGE(r.exit_code == 0, r.output);
  CHECK(loads() == 1);  // the scanner child, never the host
  r = softservo::testing::run_command(validate);
  CHECK_MESSAGE(r.exit_code == 0, r.output);
  CHECK(loads() == 1);  // the cached scan: no child, and still not the host
  r = softservo::testing::run_command(validate + " --set 'features[0].plugin=\"test_announcing\"'");
  CHECK_MESSAGE(r.exit_code == 0, r.output);
  CHECK(loads() == 2);  // the pipeline uses it: the host loads it
  r = softservo::testing::run_command(env + softservo::testing::host_binary() + " plugins --plugin-path " +
                                      (dir / "plugins").string());
  CHECK(r.output.find("test_announcing") != std::string::npos);
  CHECK(loads() == 3);  // a listing loads every library
  // An older host's cache (no header, no index) is not trusted: scanned again.
  const fs::path lib = fs::weakly_canonical(dir / "plugins" / "announcing_plugin.so");
  std::ofstream(dir / "cache" / "softservo" / "plugin-probe.tsv")
      << lib.string() << "\t" << fs::file_size(lib) << " 0 safe\t\n";
  r = softservo::testing::run_command(validate);
  CHECK_MESSAGE(r.exit_code == 0, r.output);
  CHECK(loads() == 4);
  // Another SDK's verdict on the same file is neither used nor dropped: two
  // installed hosts share one cache.
  const fs::path cache = dir / "cache" / "softservo" / "plugin-probe.tsv";
  std::ofstream(cache, std::ios::app) << lib.string() << "\t" << fs::file_size(lib)
                                      << " 0 0 0 0 9.9.9/9.9 unsafe\tother\t\n";
  r = softservo::testing::run_command(validate + " --set 'features[0].plugin=\"test_announcing\"'");
  CHECK_MESSAGE(r.exit_code == 0, r.output);
  CHECK(loads() == 5);  // the host itself: its own verdict is cached
  fs::copy_file(test_plugin("announcing_plugin"), dir / "plugins" / "announcing_plugin.so",
                fs::copy_options::overwrite_existing);  // a new mtime: scanned again, and the cache rewritten
  r = softservo::testing::run_command(validate);
  CHECK(loads() == 6);
  std::ifstream in(cache);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  CHECK(text.find("9.9.9/9.9 unsafe\tother") != std::string::npos);
}

namespace {

namespace fs = std::filesystem;

// `from`'s bytes, padded with zeros to `size` (an ELF file ends where its
// section table says; what follows is never read).
void write_padded(const fs::path& from, const fs::path& to, std::uintmax_t size) {
  std::ifstream in(from, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  bytes.resize(static_cast<std::size_t>(size), '\0');
  std::ofstream(to, std::ios::binary | std::ios::trunc) << bytes;
}

}  // namespace

TEST_CASE("the probe cache is not fooled by a library swapped in with the same size and mtime") {
  const fs::path dir = fs::path(SOFTSERVO_BINARY_DIR) / "test-runs" / "probe-swap";
  const fs::path good = test_plugin("good_plugin"), bad = test_plugin("crashing_at_exit_plugin");
  const std::uintmax_t size = std::max(fs::file_size(good), fs::file_size(bad));
  for (const bool in_place : {false, true}) {
    CAPTURE(in_place);
    fs::remove_all(dir);
    fs::create_directories(dir / "plugins");
    const fs::path lib = dir / "plugins" / "swapped.so";
    write_padded(good, lib, size);
    const std::string plugins = "XDG_CACHE_HOME=" + (dir / "cache").string() + " SOFTSERVO_PLUGIN_PROBE=on " +
                                softservo::testing::host_binary() + " plugins --plugin-path " +
                                (dir / "plugins").string() + " 2>&1";
    auto r = softservo::testing::run_command(plugins);
    REQUIRE_MESSAGE(r.exit_code == 0, r.output);
    REQUIRE(r.output.find("warning: skipped") == std::string::npos);  // judged safe, and cached
    const auto mtime = fs::last_write_time(lib);
    if (in_place) {
      write_padded(bad, lib, size);  // the same inode: its ctime changes
    } else {
      write_padded(bad, dir / "plugins" / "new.tmp", size);  // a new inode, renamed over it
      fs::rename(dir / "plugins" / "new.tmp", lib);
    }
    fs::last_write_time(lib, mtime);
    REQUIRE(fs::file_size(lib) == size);
    r = softservo::testing::run_command(plugins);
    INFO(r.output);
    CHECK(r.exit_code == 0);  // not SIGSEGV: probed again, and skipped
    CHECK(r.output.find("crashed at exit") != std::string::npos);
  }
}

// A probe that runs out of time says more of the moment (a loaded machine, a
// cold disk, a child at a low priority) than of the library: the library is
// skipped with the reason, and probed again by the next command, not
// remembered as hung until it is rebuilt.
TEST_CASE("a library that hangs while loading is skipped by name, and probed again next time") {
  const fs::path dir = fs::path(SOFTSERVO_BINARY_DIR) / "test-runs" / "probe-hang";
  fs::remove_all(dir);
  fs::create_directories(dir / "plugins");
  fs::copy_file(test_plugin("hanging_at_load_plugin"), dir / "plugins" / "hanging_at_load_plugin.so");
  const std::string plugins = "XDG_CACHE_HOME=" + (dir / "cache").string() + " SOFTSERVO_PLUGIN_PROBE=on " +
                              softservo::testing::host_binary() + " plugins --plugin-path " +
                              (dir / "plugins").string() + " 2>&1";
  // Half a second for the hang; the default 10 s for the probe that must pass (a loaded machine).
  auto r =
      softservo::testing::run_command("SOFTSERVO_TEST_HANG_AT_LOAD=1 SOFTSERVO_PLUGIN_PROBE_TIMEOUT=0.5 " + plugins);
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK(r.output.find("hanging_at_load_plugin.so: hung while loading (no answer within 0.5 s)") != std::string::npos);
  CHECK(r.output.find("test_hanging_at_load") == std::string::npos);
  r = softservo::testing::run_command(plugins);  // the library loads now
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK(r.output.find("hung") == std::string::npos);
  CHECK(r.output.find("test_hanging_at_load") != std::string::npos);
  // A malformed timeout is named, and the default used.
  r = softservo::testing::run_command(
      "SOFTSERVO_PLUGIN_PROBE_TIMEOUT=soon XDG_CACHE_HOME=" + (dir / "cache2").string() + " " +
      softservo::testing::host_binary() + " plugins --plugin-path " + (dir / "plugins").string() + " 2>&1");
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK(r.output.find("SOFTSERVO_PLUGIN_PROBE_TIMEOUT='soon' is not a number of seconds") != std::string::npos);
  CHECK(r.output.find("test_hanging_at_load") != std::string::npos);
}

TEST_CASE("the probe cache as a FIFO, /dev/zero or /dev/full is not used, and nothing hangs") {
  const fs::path dir = fs::path(SOFTSERVO_BINARY_DIR) / "test-runs" / "probe-special";
  for (const std::string special : {"fifo", "/dev/zero", "/dev/full"}) {
    CAPTURE(special);
    fs::remove_all(dir);
    fs::create_directories(dir / "cache" / "softservo");
    const fs::path cache = dir / "cache" / "softservo" / "plugin-probe.tsv";
    if (special == "fifo")
      REQUIRE(::mkfifo(cache.c_str(), 0644) == 0);
    else
      fs::create_symlink(special, cache);
    const auto r = softservo::testing::run_argv(
        {"/bin/sh", "-c",
         "XDG_CACHE_HOME=" + (dir / "cache").string() + " SOFTSERVO_PLUGIN_PROBE=on " +
             softservo::testing::host_binary() + " plugins --plugin-path " + SOFTSERVO_TEST_PLUGIN_DIR + " 2>&1"},
        60);
    INFO(r.output);
    CHECK(!r.exit.timed_out);
    CHECK(r.exit_code == 0);
    CHECK(r.output.find("warning: plugin probe cache " + cache.string() + " is not a regular file: not used") !=
          std::string::npos);
    CHECK(!fs::is_regular_file(fs::symlink_status(cache)));  // left as the user made it
  }
}

// A probe cache that lists a component its library does not provide (a
// stale or tampered index): the error names the library and says so, and
// never suggests the very name that was asked for.
TEST_CASE("a component the probe cache lists but its library lacks is named with that library") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(SOFTSERVO_BINARY_DIR) / "test-runs" / "poisoned-index";
  fs::remove_all(dir);
  fs::create_directories(dir / "plugins");
  fs::copy_file(test_plugin("announcing_plugin"), dir / "plugins" / "announcing_plugin.so");
  const std::string env = "XDG_CACHE_HOME=" + (dir / "cache").string() + " SOFTSERVO_PLUGIN_PROBE=on ";
  const std::string validate = env + softservo::testing::host_binary() + " validate " +
                               softservo::testing::source_path("configs/linear_point_2dof.toml") + " --plugin-path " +
                               (dir / "plugins").string();
  auto r = softservo::testing::run_command(validate);  // writes the cache
  REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  const fs::path cache = dir / "cache" / "softservo" / "plugin-probe.tsv";
  const fs::path lib = fs::weakly_canonical(dir / "plugins" / "announcing_plugin.so");
  std::string text;
  {
    std::ifstream in(cache);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  // The library's findings end its line, each ending in an (escaped) newline: one more.
  const auto row = text.find(lib.string() + "\t");
  REQUIRE(row != std::string::npos);
  const auto end = text.find('\n', row);
  REQUIRE(end != std::string::npos);
  text.insert(end, "component\\tfeature\\tphantom\\n");
  std::ofstream(cache, std::ios::trunc) << text;

  r = softservo::testing::run_command(validate + " --set 'features[0].plugin=\"phantom\"'");
  CHECK(r.exit_code != 0);
  const std::string first = r.output.substr(0, r.output.find('\n'));
  CHECK_MESSAGE(first.find("unknown feature 'phantom': " + lib.string() +
                           " listed it but did not provide it when loaded") != std::string::npos,
                r.output);
  CHECK_MESSAGE(r.output.find("did you mean 'phantom'") == std::string::npos, r.output);
}
