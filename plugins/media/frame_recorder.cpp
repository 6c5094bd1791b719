#include "frame_recorder.hpp"

#include <softservo/error.hpp>

#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <filesystem>
#include <system_error>

namespace fs = std::filesystem;

namespace softservo::media {

FrameRecorder::FrameRecorder(const std::string& dir) : dir_(dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw Error("record: cannot create folder " + dir + ": " + ec.message());
  const fs::path index = fs::path(dir) / "index.csv";
  if (fs::exists(index))
    throw Error("record: " + dir + " already holds a recording (index.csv); choose another folder");
  index_.open(index);
  if (!index_) throw Error("record: cannot write " + index.string());
  index_ << "index,t,file\n";
  index_.flush();
}

FrameRecorder::~FrameRecorder() { close(); }

void FrameRecorder::close() {
  if (index_.is_open()) index_.close();
}

bool FrameRecorder::record(const Frame& f) {
  if (!index_.is_open()) {
    error_ = "record: the recording is closed";
    return false;
  }
  if (f.image.empty() || f.index == last_index_) return true;
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06lld.png", static_cast<long long>(written_));
  const std::string path = (fs::path(dir_) / name).string();
  try {
    // Fastest zlib level: PNG is lossless at every level, and the host
    // pays this per frame.
    if (!cv::imwrite(path, f.image, {cv::IMWRITE_PNG_COMPRESSION, 1})) {
      error_ = "record: cannot write " + path;
      return false;
    }
  } catch (const std::exception& e) {
    error_ = "record: cannot write " + path + ": " + e.what();
    return false;
  }
  char t[40];
  std::snprintf(t, sizeof t, "%.17g", f.t);
  index_ << f.index << ',' << t << ',' << name << '\n';
  // Flushed per frame so an interrupted run leaves a replayable recording.
  index_.flush();
  if (!index_) {
    error_ = "record: cannot append to " + dir_ + "/index.csv";
    return false;
  }
  last_index_ = f.index;
  ++written_;
  return true;
}

}  // namespace softservo::media
