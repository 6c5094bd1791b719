#include "output_path.hpp"

#include <filesystem>

namespace softservo::media {

std::string output_path(const Context& ctx, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute() || ctx.out_dir.empty()) return p.lexically_normal().string();
  return (std::filesystem::path(ctx.out_dir) / p).lexically_normal().string();
}

}  // namespace softservo::media
