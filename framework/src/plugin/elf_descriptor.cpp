#include "plugin/elf_descriptor.hpp"

#include <Eigen/Core>

#include <elf.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

namespace softservo::host {

namespace {

std::string fixed(const char* s, std::size_t n) { return std::string(s, strnlen(s, n)); }

// Reads exactly [off, off + len) of the file, or fails: a short read means a
// truncated file, never a partial header.
bool read_at(int fd, std::uint64_t size, std::uint64_t off, void* out, std::uint64_t len) {
  if (off > size || len > size - off) return false;
  auto* p = static_cast<char*>(out);
  while (len > 0) {
    const ssize_t got = ::pread(fd, p, len, static_cast<off_t>(off));
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return false;
    p += got;
    off += static_cast<std::uint64_t>(got);
    len -= static_cast<std::uint64_t>(got);
  }
  return true;
}

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

// Only the ELF header, the section table, the section names and the
// descriptor itself are read (a few KiB whatever the file's size): a huge
// or sparse file costs nothing, and a FIFO or device is refused before any
// read (O_NONBLOCK: opening a FIFO does not wait for a writer).
std::variant<PluginDescriptor, std::string> read_descriptor(const std::string& path) {
  Fd f;
  f.fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (f.fd < 0) return std::string("cannot open file: ") + std::strerror(errno);
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) return std::string("cannot stat file: ") + std::strerror(errno);
  if (!S_ISREG(st.st_mode)) return "not a regular file (a directory, FIFO, device or socket)";
  const auto size = static_cast<std::uint64_t>(st.st_size);
  Elf64_Ehdr eh;
  if (!read_at(f.fd, size, 0, &eh, sizeof eh) || std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0)
    return "not a shared library (no ELF header)";
  if (eh.e_ident[EI_CLASS] != ELFCLASS64 || eh.e_ident[EI_DATA] != ELFDATA2LSB)
    return "not a 64-bit little-endian ELF library";
  if (eh.e_shentsize != sizeof(Elf64_Shdr) || eh.e_shnum == 0 || eh.e_shstrndx >= eh.e_shnum)
    return "truncated or malformed ELF section table";
  std::vector<Elf64_Shdr> sections(eh.e_shnum);
  if (!read_at(f.fd, size, eh.e_shoff, sections.data(), std::uint64_t(eh.e_shnum) * sizeof(Elf64_Shdr)))
    return "truncated or malformed ELF section table";
  const Elf64_Shdr& names_hdr = sections[eh.e_shstrndx];
  constexpr std::uint64_t kMaxNames = 1u << 20;  // section names of a real library are a few hundred bytes
  if (names_hdr.sh_size > kMaxNames) return "malformed ELF section names (too large)";
  std::vector<char> names(names_hdr.sh_size);
  if (!read_at(f.fd, size, names_hdr.sh_offset, names.data(), names.size())) return "truncated ELF section names";
  for (const Elf64_Shdr& sh : sections) {
    if (sh.sh_name >= names.size()) continue;
    if (fixed(names.data() + sh.sh_name, names.size() - sh.sh_name) != SOFTSERVO_DESCRIPTOR_SECTION) continue;
    PluginDescriptor d;
    if (sh.sh_size < sizeof(PluginDescriptor) || !read_at(f.fd, size, sh.sh_offset, &d, sizeof d))
      return "descriptor section is too small (built with an incompatible SDK?)";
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
    return "Eigen heap mismatch: plugin allocates Eigen storage " + describe_eigen_heap(d.eigen_heap) + ", host " +
           describe_eigen_heap(SOFTSERVO_EIGEN_HEAP_ABI) +
           "; storage resized on one side and freed on the other would corrupt the heap (build the plugin with "
           "the host's flags: the same -m options and sanitizers)";
  return {};
}

std::string describe_eigen_heap(std::uint32_t abi) {
  return std::to_string(abi & 0xffu) + "-byte aligned via " + ((abi & 0x100u) ? "malloc" : "Eigen's own allocator");
}

}  // namespace softservo::host
