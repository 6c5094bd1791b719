// What only libsoftservo-host itself knows: its version and where it was
// installed. Compiled into the shared library alone (the static host the
// tests link is not installed anywhere).
#include "softservo/host.hpp"
#include "softservo/version.hpp"

#include "util/library_dir.hpp"

#include <filesystem>

namespace softservo {

const char* version() { return SOFTSERVO_SDK_VERSION; }

std::string program_path() {
  return (std::filesystem::path(host::host_code_dir()).parent_path() / "bin" / "softservo").string();
}

}  // namespace softservo
