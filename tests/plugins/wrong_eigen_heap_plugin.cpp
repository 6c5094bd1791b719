// A descriptor recording another Eigen heap ABI than the host's — what a
// plugin built with -mavx records (32-byte alignment, Eigen's own aligned
// allocator) next to a plain x86-64 host (16 bytes via malloc). A PointSet it
// resized and the host freed would corrupt the heap: the host must refuse it
// without loading it.
#include "test_feature.hpp"

namespace {
constexpr unsigned kHost = SOFTSERVO_EIGEN_HEAP_ABI;
constexpr unsigned kOther = (kHost & 0xffu) == 32 ? (16u | 0x100u | 0x10000u) : (32u | 0x10000u);
}  // namespace

extern "C" __attribute__((section(SOFTSERVO_DESCRIPTOR_SECTION), used, visibility("default")))
const softservo::PluginDescriptor softservo_plugin_descriptor = {"SOFTSERVO-PLUG1",
                                                                 SOFTSERVO_ABI_MAJOR,
                                                                 SOFTSERVO_API_MINOR,
                                                                 SOFTSERVO_SDK_VERSION,
                                                                 SOFTSERVO_COMPILER_ID,
                                                                 SOFTSERVO_EIGEN_VERSION_NUMBER,
                                                                 kOther,
                                                                 "wrong_eigen_heap_plugin"};

// If the host ever ran this library's code, this would take it down.
extern "C" __attribute__((visibility("default"))) const softservo::ComponentList* softservo_plugin_components() {
  __builtin_trap();
}
