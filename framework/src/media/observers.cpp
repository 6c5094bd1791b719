#include "media/observers.hpp"

#include "softservo/error.hpp"

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <iostream>

namespace softservo::host {

namespace {

int video_fourcc(const std::string& path) {
  const bool mp4 = path.size() > 4 && path.substr(path.size() - 4) == ".mp4";
  return mp4 ? cv::VideoWriter::fourcc('m', 'p', '4', 'v') : cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
}

// OpenCV picks the container by the file name; for a name it cannot write
// (x.txt) it threw a many-line assertion at the first frame, and the run
// went on without its video. Tried once before the run instead, quietly.
void check_video_path(const std::string& path, double fps) {
  const auto level = cv::utils::logging::getLogLevel();
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  bool opened = false;
  try {
    cv::VideoWriter probe;
    opened = probe.open(path, video_fourcc(path), fps, cv::Size(64, 48), true);
  } catch (const std::exception&) {
    opened = false;
  }
  cv::utils::logging::setLogLevel(level);
  std::error_code ec;
  std::filesystem::remove(path, ec);  // the probe's empty file; the run writes its own
  if (!opened) throw Error("--video " + path + ": cannot write a video of that name (use a .avi or .mp4 file name)");
}

}  // namespace

VideoObserver::VideoObserver(const PipelineConfig& cfg, std::string path, double fps)
    : overlay_(cfg), path_(std::move(path)), clock_(fps) {
  const auto parent = std::filesystem::path(path_).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  if (ec) throw Error("--video " + path_ + ": cannot create " + parent.string() + ": " + ec.message());
  check_video_path(path_, clock_.fps());
}

void VideoObserver::on_cycle(const View& v) {
  if (failed_ || !clock_.due(v)) return;
  try {
    overlay_.draw(v, canvas_);
    if (!writer_.isOpened()) {
      if (!writer_.open(path_, video_fourcc(path_), clock_.fps(), canvas_.size(), true))
        throw std::runtime_error("cannot open a video writer for " + path_ + " (try a .avi file name)");
    }
    writer_.write(canvas_);
    ++frames_;
  } catch (const std::exception& e) {
    const std::string what = e.what();  // OpenCV's own messages span lines: the first says it
    std::cerr << "warning: --video stopped: " << what.substr(0, what.find('\n')) << "\n";
    failed_ = true;
  }
}

void VideoObserver::on_finish(const View&) { writer_.release(); }

SnapshotObserver::SnapshotObserver(const PipelineConfig& cfg, std::string dir) : overlay_(cfg), dir_(std::move(dir)) {
  std::filesystem::create_directories(dir_);
}

void SnapshotObserver::save(const View& v, const char* name) {
  try {
    cv::Mat img;
    overlay_.draw(v, img);
    if (!cv::imwrite(dir_ + "/" + name, img)) throw std::runtime_error("cannot write " + dir_ + "/" + name);
  } catch (const std::exception& e) {
    std::cerr << "warning: --snapshot: " << e.what() << "\n";
  }
}

void RecordObserver::on_cycle(const View& v) {
  if (failed_ || !v.frame) return;
  if (!recorder_.record(*v.frame)) {
    std::cerr << "warning: --record stopped: " << recorder_.error() << "\n";
    failed_ = true;
  }
}

}  // namespace softservo::host

#include <opencv2/highgui.hpp>

namespace softservo::host {

DisplayObserver::DisplayObserver(const PipelineConfig& cfg) : overlay_(cfg) {
  if (!has_graphical_session())
    throw Error("--display needs a graphical session (DISPLAY is not set); use --video FILE or --snapshot instead");
  cv::namedWindow("softservo", cv::WINDOW_AUTOSIZE);
}

void DisplayObserver::on_cycle(const View& v) {
  if (!clock_.due(v)) return;
  overlay_.draw(v, canvas_);
  cv::imshow("softservo", canvas_);
  cv::waitKey(1);
}

void DisplayObserver::on_finish(const View&) { cv::destroyWindow("softservo"); }

}  // namespace softservo::host
