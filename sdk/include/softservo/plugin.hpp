// softservo/plugin.hpp — how a library exports its components.
//
// In exactly one .cpp of the library:
//
//   #include <softservo/plugin.hpp>
//
//   struct AreaSettings {                  // the parameters, declared once
//     std::string orientation;
//     static const softservo::SettingsSpec<AreaSettings>& spec() {
//       static const auto s = [] {
//         softservo::SettingsSpec<AreaSettings> s;
//         s.field("orientation", &AreaSettings::orientation)
//             .def("ccw").one_of({"ccw", "cw"}).doc("sign convention");
//         return s;
//       }();
//       return s;
//     }
//   };
//   // AreaFeature(const Context& ctx) reads them: ctx.params.as<AreaSettings>()
//
//   SOFTSERVO_PLUGIN(my_features,
//                    softservo::describe<AreaFeature>("area", "1.0.0",
//                        "area of a polygon of points", AreaSettings::spec()))
//
// The macro emits two things:
//   * a plain-data descriptor in its own ELF section, read by the host from
//     the file *before* the library is loaded (rule 1 of the plugin rules,
//     docs/architecture.md §3);
//   * softservo_plugin_components(), which the host calls once after the
//     checks pass, inside a try/catch (rule 2). The component list is built
//     lazily inside it, so no code of the plugin runs at dlopen() time.
//
// Do not give your library global objects with constructors that can fail:
// they run at dlopen(), before the host can catch anything.
#pragma once

#include "softservo/camera.hpp"
#include "softservo/component.hpp"
#include "softservo/controller.hpp"
#include "softservo/estimator.hpp"
#include "softservo/feature.hpp"
#include "softservo/observer.hpp"
#include "softservo/robot.hpp"
#include "softservo/settings.hpp"
#include "softservo/tracker.hpp"
#include "softservo/version.hpp"
#include "softservo/world.hpp"

#include <Eigen/Core>

#include <memory>
#include <type_traits>
#include <vector>

namespace softservo {

namespace detail {

template <class T, std::size_t... J>
constexpr Kind kind_of(std::index_sequence<J...>) {
  constexpr int matches = (0 + ... + (std::is_base_of_v<InterfaceAt<J>, T> ? 1 : 0));
  static_assert(matches == 1, "T must derive from the interface of exactly one kind (softservo/kinds.hpp)");
  Kind k{};
  ((std::is_base_of_v<InterfaceAt<J>, T> ? (k = kKinds[J].kind, 0) : 0), ...);
  return k;
}

}  // namespace detail

// The kind of component class T: the row of softservo/kinds.hpp whose
// interface T derives from.
template <class T>
constexpr Kind kind_of() {
  return detail::kind_of<T>(std::make_index_sequence<kKindCount>{});
}

// The description of component class T, which must be constructible from a
// `const Context&`.
template <class T>
ComponentInfo describe(std::string name, std::string version, std::string description, std::vector<ParamSpec> params,
                       std::vector<std::string> traits = {}) {
  ComponentInfo info;
  info.kind = kind_of<T>();
  info.name = std::move(name);
  info.version = std::move(version);
  info.description = std::move(description);
  info.params = std::move(params);
  info.traits = std::move(traits);
  info.make = [](const Context& ctx) -> std::unique_ptr<Component> { return std::make_unique<T>(ctx); };
  return info;
}

// The same, with the parameters of settings struct S (softservo/settings.hpp).
template <class T, class S>
ComponentInfo describe(std::string name, std::string version, std::string description, const SettingsSpec<S>& settings,
                       std::vector<std::string> traits = {}) {
  return describe<T>(std::move(name), std::move(version), std::move(description), settings.params(), std::move(traits));
}

using ComponentList = std::vector<ComponentInfo>;

}  // namespace softservo

#define SOFTSERVO_EIGEN_VERSION_NUMBER (EIGEN_WORLD_VERSION * 10000u + EIGEN_MAJOR_VERSION * 100u + EIGEN_MINOR_VERSION)

#define SOFTSERVO_PLUGIN(LIBRARY_NAME, ...)                                                                           \
  extern "C" __attribute__((section(SOFTSERVO_DESCRIPTOR_SECTION), used, visibility("default")))                      \
  const ::softservo::PluginDescriptor softservo_plugin_descriptor = {                                                 \
      "SOFTSERVO-PLUG1",        SOFTSERVO_ABI_MAJOR,   SOFTSERVO_API_MINOR,                                           \
      SOFTSERVO_SDK_VERSION,    SOFTSERVO_COMPILER_ID, SOFTSERVO_EIGEN_VERSION_NUMBER,                                \
      SOFTSERVO_EIGEN_HEAP_ABI, #LIBRARY_NAME};                                                                       \
  extern "C" __attribute__((visibility("default"))) const ::softservo::ComponentList* softservo_plugin_components() { \
    static const ::softservo::ComponentList list{__VA_ARGS__};                                                        \
    return &list;                                                                                                     \
  }
