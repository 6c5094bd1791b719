// The loader's two rules (docs/architecture.md §3): the descriptor is checked before any
// plugin code runs, and nothing a plugin does at load time takes the host down.
#include "plugin/elf_descriptor.hpp"
#include "plugin/registry.hpp"
#include "softservo/feature.hpp"
#include "test_support.hpp"

#include <doctest/doctest.h>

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
}

TEST_CASE("the descriptor is read from the file without loading it") {
  auto d = read_descriptor(test_plugin("wrong_abi_plugin"));
  REQUIRE(std::holds_alternative<PluginDescriptor>(d));
  CHECK(std::get<PluginDescriptor>(d).abi_major == 99);
  // The library has a static constructor that traps: had it been loaded,
  // this process would have died before reaching this line.
  CHECK(check_descriptor(std::get<PluginDescriptor>(d)).find("ABI mismatch") == 0);
}
