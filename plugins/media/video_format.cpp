#include "video_format.hpp"

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>
#include <system_error>

#include <unistd.h>

namespace softservo::media {

namespace fs = std::filesystem;

int video_fourcc(const std::string& path) {
  return fs::path(path).extension() == ".mp4" ? cv::VideoWriter::fourcc('m', 'p', '4', 'v')
                                              : cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
}

bool can_write_video_named(const std::string& path, double fps) {
  std::error_code ec;
  const fs::path dir = fs::temp_directory_path(ec);
  const fs::path probe = (ec ? fs::path(".") : dir) /
                         ("softservo-video-probe-" + std::to_string(::getpid()) + fs::path(path).extension().string());
  const auto level = cv::utils::logging::getLogLevel();
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  bool opened = false;
  try {
    cv::VideoWriter writer;
    opened = writer.open(probe.string(), video_fourcc(path), fps, cv::Size(64, 48), true);
  } catch (const std::exception&) {
    opened = false;
  }
  cv::utils::logging::setLogLevel(level);
  fs::remove(probe, ec);
  return opened;
}

}  // namespace softservo::media
