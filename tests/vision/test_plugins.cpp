// The two plugin libraries as the host sees them: they load, export the
// components the issue names with the right kinds, every parameter is
// documented, and their factories build working objects.
#include "vision_support.hpp"

#include <softservo/plugin.hpp>

#include <doctest/doctest.h>

#include <dlfcn.h>

#include <set>
#include <string>

using namespace softservo;

namespace {
const ComponentList& components_of(const char* file) {
  const std::string path = std::string(SOFTSERVO_PLUGIN_DIR) + "/" + file;
  void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);  // kept loaded: the objects it makes live on
  INFO(path, ": ", (h ? "" : dlerror()));
  REQUIRE(h != nullptr);
  auto* desc = static_cast<const PluginDescriptor*>(dlsym(h, "softservo_plugin_descriptor"));
  REQUIRE(desc != nullptr);
  CHECK(desc->abi_major == SOFTSERVO_ABI_MAJOR);
  using Fn = const ComponentList* (*)();
  auto fn = reinterpret_cast<Fn>(dlsym(h, "softservo_plugin_components"));
  REQUIRE(static_cast<bool>(fn));
  return *fn();
}
}  // namespace

TEST_CASE("softservo_trackers exports lucas_kanade, markers and contour") {
  const ComponentList& list = components_of("softservo_trackers.so");
  std::set<std::string> names;
  for (const auto& c : list) {
    names.insert(c.name);
    CHECK(c.kind == Kind::Tracker);
    CHECK(!c.description.empty());
    for (const auto& p : c.params) {
      INFO(c.name, ".", p.name());
      CHECK(!p.doc().empty());
    }
    auto obj = c.make(vision_test::context_for(c.params));
    CHECK(dynamic_cast<Tracker*>(obj.get()) != nullptr);
  }
  CHECK(names == std::set<std::string>{"lucas_kanade", "markers", "contour"});
}

TEST_CASE("softservo_cameras exports video and device") {
  const ComponentList& list = components_of("softservo_cameras.so");
  std::set<std::string> names;
  for (const auto& c : list) {
    names.insert(c.name);
    CHECK(c.kind == Kind::Camera);
    for (const auto& p : c.params) {
      INFO(c.name, ".", p.name());
      CHECK(!p.doc().empty());
    }
    auto obj = c.make(vision_test::context_for(c.params, {{"path", std::string("x.mp4")}}));
    CHECK(dynamic_cast<Camera*>(obj.get()) != nullptr);
  }
  CHECK(names == std::set<std::string>{"video", "device"});
}
