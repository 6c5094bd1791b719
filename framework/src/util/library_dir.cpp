#include "util/library_dir.hpp"

#include <filesystem>

#include <dlfcn.h>

namespace softservo::host {

namespace fs = std::filesystem;

std::string host_code_dir() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<const void*>(&host_code_dir), &info) == 0 || !info.dli_fname) return {};
  std::error_code ec;
  const fs::path file = fs::canonical(info.dli_fname, ec);
  return ec ? std::string() : file.parent_path().string();
}

std::string executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

}  // namespace softservo::host
