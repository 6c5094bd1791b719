// softservo/version.hpp — the versions a plugin is built against, and the ABI
// descriptor every plugin library carries.
//
// Compatibility rules (checked by the host before it runs any code of a plugin):
//   * ABI major must be equal. It changes when any interface in sdk/ changes
//     layout or virtual-function order; a plugin built for another major cannot
//     be called safely.
//   * API minor of the plugin must be <= the host's. Minors only add things
//     (new optional virtuals at the end of a class are NOT allowed — they break
//     vtables — so in practice a minor adds free functions, new kinds or new
//     fields in descriptors that older plugins leave zero).
//   * Compiler id and Eigen version must be equal: Eigen types cross the
//     interface by reference and std::string / std::vector cross it by value.
//   * Eigen's heap ABI must be equal (when the plugin records it): a
//     PointSet a tracker resizes is freed by the host, so both must allocate
//     Eigen storage the same way. It differs between, e.g., a plugin built
//     with -mavx (32-byte alignment, Eigen's own aligned allocator) and a
//     plain host (16 bytes, malloc), or a sanitizer build and a plain one.
#pragma once

#include <cstdint>

#define SOFTSERVO_ABI_MAJOR 1
// The API minors, each adding to the one before (CHANGELOG.md has them too):
//   1: Context::identifying, Identifiable; EstimatorInput feature_jacobian and s, ControlInput feature_jacobian
//   2: stop_requested() (interrupt.hpp), Interrupted
//   3: Kind::Observer (observer.hpp)
//   4: DeferredPixels, PixelFree (deferred_pixels.hpp)
//   5: csv::Reader (csv.hpp), ChildProcess (process.hpp)
//   6: InputFault (input_fault.hpp)
//   7: Logger, Context::log, LogThrottle (log.hpp) and the router (log_router.hpp); LowPassFilter
//      (lowpass_filter.hpp); SettingsSpec::defaulted, describe() of a SettingsSpec, Params::find
//      (Context::log is appended after every other member: a plugin of minor <= 6 reads the same layout)
//   8: Context::clock and Context::out_dir; PickWindow (pick_window.hpp); an observer that wants the
//      overlay gets it in on_start and on_finish too
//   9: m feature values, n ≤ m robot coordinates: Context::robot_dim and
//      robot_coordinates(), ControlOutput(m, n), RobustSolver(m, n, ...) for
//      the least-squares Â⁺, ParamSpec::per_robot_coordinate(). A plugin of
//      an older minor assumes Â square: the host gives it only m = n tasks.
//      (Context::robot_dim is appended after Context::out_dir.)
//  10: Relearnable (estimator.hpp), the second interface the host's progress
//      monitor asks an estimator to learn Â again through (dynamic_cast; an
//      older estimator lacks it and is never asked)
//  11: angle coordinates: AngleCoordinates, wrapped_difference() (angles.hpp), Context::eta_periods
//      (appended after Context::robot_dim). A feature of an older minor declares no angles.
//  12: workspace: Workspace (workspace.hpp), the second interface through which a robot declares
//      the box its coordinates stay inside (dynamic_cast; a robot of an older minor declares none)
// The minor each optional interface came with, for a plugin that tests for it.
#define SOFTSERVO_API_MINOR_RELEARN 10
#define SOFTSERVO_API_MINOR_ANGLES 11
#define SOFTSERVO_API_MINOR_WORKSPACE 12
#define SOFTSERVO_API_MINOR 12
// The one version number of softservo: CMake reads it from here for the
// project, the package and the libraries' file names (cmake/Version.cmake).
#define SOFTSERVO_SDK_VERSION "0.1.0"

// One string naming the compiler and its major/minor version, e.g. "GNU 12.2".
#define SOFTSERVO_STR2(x) #x
#define SOFTSERVO_STR(x) SOFTSERVO_STR2(x)
#if defined(__clang__)
#define SOFTSERVO_COMPILER_ID "Clang " SOFTSERVO_STR(__clang_major__) "." SOFTSERVO_STR(__clang_minor__)
#elif defined(__GNUC__)
#define SOFTSERVO_COMPILER_ID "GNU " SOFTSERVO_STR(__GNUC__) "." SOFTSERVO_STR(__GNUC_MINOR__)
#else
#define SOFTSERVO_COMPILER_ID "unknown"
#endif

// How the including translation unit's Eigen (include <Eigen/Core> first)
// allocates heap storage: the alignment it needs (bits 0-7), whether malloc
// already gives it (bit 8; else Eigen's own aligned allocator, whose blocks
// only its own free can release), and bit 16 so that a recorded value is
// never 0.
#define SOFTSERVO_EIGEN_HEAP_ABI \
  (static_cast<unsigned>(EIGEN_MAX_ALIGN_BYTES) | (EIGEN_MALLOC_ALREADY_ALIGNED ? 1u << 8 : 0u) | (1u << 16))

namespace softservo {

// Magic bytes at the start of the descriptor: lets the host tell "not a
// softservo plugin" from "a softservo plugin of another version".
inline constexpr char kDescriptorMagic[16] = "SOFTSERVO-PLUG1";

// The ELF section the descriptor lives in. The host reads this section from
// the file on disk, without dlopen(), so no code of the plugin (not even its
// static constructors) runs before the versions are checked.
#define SOFTSERVO_DESCRIPTOR_SECTION "softservo_abi"

// Plain data only: fixed-size arrays, no pointers (pointers would need
// relocation, i.e. loading, before they mean anything).
struct PluginDescriptor {
  char magic[16];               // kDescriptorMagic
  std::uint32_t abi_major;      // SOFTSERVO_ABI_MAJOR at build time
  std::uint32_t api_minor;      // SOFTSERVO_API_MINOR at build time
  char sdk_version[16];         // SOFTSERVO_SDK_VERSION at build time
  char compiler[32];            // SOFTSERVO_COMPILER_ID at build time
  std::uint32_t eigen_version;  // EIGEN_WORLD*10000 + MAJOR*100 + MINOR
  std::uint32_t eigen_heap;     // SOFTSERVO_EIGEN_HEAP_ABI at build time; 0 = not recorded
  char library[48];             // the library's own name, e.g. "softservo_features"
};
static_assert(sizeof(PluginDescriptor) == 128, "descriptor layout is part of the ABI");

}  // namespace softservo
