#include "plugin/elf_descriptor.hpp"

#include <Eigen/Core>

#include <elf.h>

#include <cstring>
#include <fstream>
#include <vector>

namespace softservo::host {

namespace {

std::string fixed(const char* s, std::size_t n) { return std::string(s, strnlen(s, n)); }

}  // namespace

std::variant<PluginDescriptor, std::string> read_descriptor(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "cannot open file";
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto fits = [&](std::uint64_t off, std::uint64_t len) { return off <= bytes.size() && len <= bytes.size() - off; };
  if (!fits(0, sizeof(Elf64_Ehdr)) || std::memcmp(bytes.data(), ELFMAG, SELFMAG) != 0)
    return "not a shared library (no ELF header)";
  Elf64_Ehdr eh;
  std::memcpy(&eh, bytes.data(), sizeof eh);
  if (eh.e_ident[EI_CLASS] != ELFCLASS64 || eh.e_ident[EI_DATA] != ELFDATA2LSB)
    return "not a 64-bit little-endian ELF library";
  if (eh.e_shentsize != sizeof(Elf64_Shdr) || eh.e_shstrndx >= eh.e_shnum ||
      !fits(eh.e_shoff, std::uint64_t(eh.e_shnum) * sizeof(Elf64_Shdr)))
    return "truncated or malformed ELF section table";
  auto section = [&](unsigned i) {
    Elf64_Shdr sh;
    std::memcpy(&sh, bytes.data() + eh.e_shoff + std::uint64_t(i) * sizeof sh, sizeof sh);
    return sh;
  };
  const Elf64_Shdr names = section(eh.e_shstrndx);
  if (!fits(names.sh_offset, names.sh_size)) return "truncated ELF section names";
  for (unsigned i = 0; i < eh.e_shnum; ++i) {
    const Elf64_Shdr sh = section(i);
    if (sh.sh_name >= names.sh_size) continue;
    const char* name = bytes.data() + names.sh_offset + sh.sh_name;
    if (fixed(name, names.sh_size - sh.sh_name) != SOFTSERVO_DESCRIPTOR_SECTION) continue;
    if (sh.sh_size < sizeof(PluginDescriptor) || !fits(sh.sh_offset, sizeof(PluginDescriptor)))
      return "descriptor section is too small (built with an incompatible SDK?)";
    PluginDescriptor d;
    std::memcpy(&d, bytes.data() + sh.sh_offset, sizeof d);
    if (std::memcmp(d.magic, kDescriptorMagic, sizeof d.magic) != 0)
      return "descriptor has the wrong magic (not a softservo plugin, or a corrupt one)";
    return d;
  }
  return "not a softservo plugin (no '" SOFTSERVO_DESCRIPTOR_SECTION "' descriptor section)";
}

std::string check_descriptor(const PluginDescriptor& d) {
  const std::string lib = fixed(d.library, sizeof d.library);
  const std::string sdk = fixed(d.sdk_version, sizeof d.sdk_version);
  const std::string compiler = fixed(d.compiler, sizeof d.compiler);
  if (lib.empty()) return "descriptor is incomplete: no library name";
  if (sdk.empty()) return "descriptor is incomplete: no SDK version";
  if (compiler.empty()) return "descriptor is incomplete: no compiler id";
  if (d.abi_major != SOFTSERVO_ABI_MAJOR)
    return "ABI mismatch: plugin has ABI major " + std::to_string(d.abi_major) + " (SDK " + sdk +
           "), host has ABI major " + std::to_string(SOFTSERVO_ABI_MAJOR) + " (SDK " SOFTSERVO_SDK_VERSION ")";
  if (d.api_minor > SOFTSERVO_API_MINOR)
    return "API too new: plugin needs API minor " + std::to_string(d.api_minor) + ", host has " +
           std::to_string(SOFTSERVO_API_MINOR) + " (update the host)";
  if (compiler != SOFTSERVO_COMPILER_ID)
    return "compiler mismatch: plugin built with '" + compiler + "', host with '" SOFTSERVO_COMPILER_ID "'";
  const unsigned eigen = EIGEN_WORLD_VERSION * 10000u + EIGEN_MAJOR_VERSION * 100u + EIGEN_MINOR_VERSION;
  if (d.eigen_version != eigen)
    return "Eigen mismatch: plugin built with Eigen " + std::to_string(d.eigen_version) + ", host with " +
           std::to_string(eigen);
  if (d.eigen_heap != 0 && d.eigen_heap != SOFTSERVO_EIGEN_HEAP_ABI)
    return "Eigen heap mismatch: plugin allocates Eigen storage " + describe_eigen_heap(d.eigen_heap) +
           ", host " + describe_eigen_heap(SOFTSERVO_EIGEN_HEAP_ABI) +
           "; storage resized on one side and freed on the other would corrupt the heap (build the plugin with "
           "the host's flags: the same -m options and sanitizers)";
  return {};
}

std::string describe_eigen_heap(std::uint32_t abi) {
  return std::to_string(abi & 0xffu) + "-byte aligned via " + ((abi & 0x100u) ? "malloc" : "Eigen's own allocator");
}

}  // namespace softservo::host
