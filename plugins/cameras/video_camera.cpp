#include "video_camera.hpp"

#include <softservo/settings.hpp>

#include <softservo/csv.hpp>
#include "softservo/error.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace softservo::cameras {

namespace {

struct VideoSettings {
  std::string path;
  double fps;
  bool loop;
  bool preload;

  static const SettingsSpec<VideoSettings>& spec() {
    using S = VideoSettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.field("path", &S::path)
          .required()
          .doc(
              "video file, image folder, printf pattern (frames/%06d.png) or a `run --record` folder; "
              "relative to the pipeline file");
      s.field("fps", &S::fps)
          .def(0.0)
          .at_least(0)
          .unit("Hz")
          .doc(
              "frame rate of the source; 0 = the video file's own (30 for image sequences); recordings use "
              "their timestamps");
      s.field("loop", &S::loop).def(false).doc("start over at the end instead of ending the run");
      s.field("preload", &S::preload)
          .def(false)
          .doc("decode every frame at start() so grab() does no file I/O or decoding (costs memory)");
      return s;
    }();
    return spec;
  }
};

}  // namespace

std::vector<ParamSpec> VideoCamera::params() { return VideoSettings::spec().params(); }

VideoCamera::VideoCamera(const Context& ctx) {
  const auto conf = ctx.params.as<VideoSettings>();
  fps_ = conf.fps;
  loop_ = conf.loop;
  preload_ = conf.preload;
  path_ = conf.path;
  if (fs::path(path_).is_relative() && !ctx.base_dir.empty()) path_ = (fs::path(ctx.base_dir) / path_).string();
}

namespace {
bool is_image(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const char* x : {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".pgm", ".ppm"})
    if (e == x) return true;
  return false;
}

std::string format_pattern(const std::string& pattern, long n) {
  char buf[4096];
  std::snprintf(buf, sizeof buf, pattern.c_str(), n);
  return buf;
}

void read_file(const std::string& name, std::vector<unsigned char>& bytes) {
  std::ifstream in(name, std::ios::binary);
  in.seekg(0, std::ios::end);
  const auto n = static_cast<std::size_t>(std::max<std::streamoff>(in.tellg(), 0));
  in.seekg(0);
  if (bytes.capacity() < n) bytes.reserve(n + n / 4);
  bytes.resize(n);
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(n));
  if (!in) bytes.clear();
}
}  // namespace

void VideoCamera::start() {
  files_.clear(), times_.clear(), indices_.clear(), cache_.clear();
  const fs::path p(path_);
  if (fs::is_directory(p) && fs::exists(p / "index.csv"))
    open_recording(p);
  else if (fs::is_directory(p))
    open_folder(p);
  else if (path_.find('%') != std::string::npos)
    open_pattern();
  else
    open_video();
  if (source_ == Source::Files && indices_.empty()) {
    if (fps_ <= 0) fps_ = 30.0;
    for (std::size_t i = 0; i < files_.size(); ++i) times_.push_back(static_cast<double>(i) / fps_);
  }
  if (indices_.empty())
    for (std::size_t i = 0; i < times_.size(); ++i) indices_.push_back(static_cast<std::int64_t>(i));
  // One pass lasts until one frame interval after its last frame.
  const std::size_t n = times_.size();
  const double interval = n >= 2 ? times_[n - 1] - times_[n - 2] : (fps_ > 0 ? 1.0 / fps_ : 1.0 / 30);
  pass_ = times_.back() - times_.front() + interval;

  decoded_ = -1;
  loaded_ = -1;
  if (preload_) preload_frames();
  if (!load(0)) throw Error("video: cannot decode the first frame of " + path_);
  width_ = current_.cols;
  height_ = current_.rows;
}

void VideoCamera::open_recording(const fs::path& p) {
  // A recording (`run --record`): a header "index,t,file", then one row
  // per frame. The columns are found by name, so a hand-made index may
  // order them as it likes or add its own.
  const std::string index = (p / "index.csv").string();
  csv::Reader in(index);
  if (!in.next()) throw Error("video: " + index + " is empty (a recording's index.csv starts index,t,file)");
  const std::vector<std::string> header = in.strings();
  const int col_index = csv::find(header, "index"), col_t = csv::find(header, "t"),
            col_file = csv::find(header, "file");
  if (col_index < 0 || col_t < 0 || col_file < 0)
    throw Error("video: " + in.where() + ": expected the columns index,t,file");
  const auto needed = static_cast<std::size_t>(std::max({col_index, col_t, col_file}));
  while (in.next()) {
    const std::string_view file = in.size() > needed ? in[static_cast<std::size_t>(col_file)] : std::string_view();
    // A recording stopped by a kill may end in a cut line (no line break):
    // kept only when it names a frame that is there (a hand-made index may
    // just lack its last line break).
    if (!in.terminated() && (file.empty() || !fs::exists(p / std::string(file)))) break;
    double idx = 0.0, t = 0.0;
    if (in.size() <= needed || !csv::parse_number(in[static_cast<std::size_t>(col_index)], idx) ||
        idx != std::floor(idx) || !csv::parse_number(in[static_cast<std::size_t>(col_t)], t) || !std::isfinite(t) ||
        file.empty())
      throw Error("video: " + in.where() + ": expected index,t,file (an integer, a time in s, a file name)");
    // grab() finds a frame by its time: they must not go back.
    if (!times_.empty() && t < times_.back())
      throw Error("video: " + in.where() + ": t = " + std::string(in[static_cast<std::size_t>(col_t)]) +
                  " s is before the previous frame's");
    indices_.push_back(static_cast<std::int64_t>(idx));
    times_.push_back(t);
    files_.push_back((p / std::string(file)).string());
  }
  if (files_.empty()) throw Error("video: recording " + path_ + " holds no frames");
  source_ = Source::Files;
}

void VideoCamera::open_folder(const fs::path& p) {
  for (const auto& e : fs::directory_iterator(p))
    if (e.is_regular_file() && is_image(e.path())) files_.push_back(e.path().string());
  std::sort(files_.begin(), files_.end());
  if (files_.empty()) throw Error("video: no image files in folder " + path_);
  source_ = Source::Files;
}

void VideoCamera::open_pattern() {
  long n = fs::exists(format_pattern(path_, 0)) ? 0 : 1;
  for (; fs::exists(format_pattern(path_, n)); ++n) files_.push_back(format_pattern(path_, n));
  if (files_.empty()) throw Error("video: no file matches pattern " + path_ + " (tried numbers 0 and 1)");
  source_ = Source::Files;
}

void VideoCamera::open_video() {
  if (!fs::exists(fs::path(path_))) throw Error("video: no such file " + path_);
  if (!capture_.open(path_)) throw Error("video: OpenCV cannot open " + path_ + " as a video");
  source_ = Source::Video;
  if (fps_ <= 0) fps_ = capture_.get(cv::CAP_PROP_FPS);
  if (!(fps_ > 0)) fps_ = 30.0;
  // The frame count of some containers is an estimate: count by decoding.
  std::int64_t n = 0;
  while (capture_.grab()) ++n;
  if (n == 0) throw Error("video: " + path_ + " has no frames");
  capture_.release();
  capture_.open(path_);
  for (std::int64_t i = 0; i < n; ++i) times_.push_back(static_cast<double>(i) / fps_);
}

void VideoCamera::preload_frames() {
  const std::size_t n = times_.size();
  cache_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!load(static_cast<std::int64_t>(i)))
      throw Error("video: cannot decode frame " + std::to_string(i) + " of " + path_);
    cache_[i] = current_.clone();
  }
  loaded_ = -1;
}

bool VideoCamera::load(std::int64_t i) {
  if (i == loaded_) return true;
  if (!cache_.empty() && !cache_[i].empty()) {
    current_ = cache_[i];  // shares the decoded frame; grab() copies out of it
    loaded_ = i;
    return true;
  }
  if (source_ == Source::Files) {
    read_file(files_[i], bytes_);
    if (bytes_.empty()) return false;
    // imdecode into an existing Mat reuses its buffer for same-size frames.
    // IMREAD_UNCHANGED keeps a grey recording grey, so a replay is the
    // same data the live run saw.
    cv::Mat m = cv::imdecode(bytes_, cv::IMREAD_UNCHANGED, &current_);
    if (m.empty()) return false;
    // Frames are 8-bit grey or BGR (camera.hpp): adapt other files.
    if (m.depth() != CV_8U) m.convertTo(current_, CV_8U, 1.0 / 256);
    if (current_.channels() == 4) cv::cvtColor(current_, current_, cv::COLOR_BGRA2BGR);
  } else {
    if (i <= decoded_) {  // rewinding (loop): reopen, seeking is unreliable across codecs
      capture_.release();
      capture_.open(path_);
      decoded_ = -1;
    }
    while (decoded_ + 1 < i) {
      if (!capture_.grab()) return false;
      ++decoded_;
    }
    if (!capture_.read(current_)) return false;
    ++decoded_;
  }
  loaded_ = i;
  return true;
}

bool VideoCamera::grab(double t, Frame& out) {
  if (times_.empty()) return false;
  const double t0 = times_.front();
  std::int64_t cycle = 0;
  double tp = t;
  if (t >= t0 + pass_) {
    if (!loop_) return false;
    cycle = static_cast<std::int64_t>(std::floor((t - t0) / pass_));
    tp = t - static_cast<double>(cycle) * pass_;
  }
  // Newest frame with time <= tp (a tiny tolerance absorbs the rounding of
  // loop times accumulated as k·δt); before the first frame, the first.
  const double eps = 1e-9;
  auto it = std::upper_bound(times_.begin(), times_.end(), tp + eps);
  const std::int64_t i = it == times_.begin() ? 0 : static_cast<std::int64_t>(it - times_.begin()) - 1;
  const std::int64_t index = indices_[i] + cycle * (indices_.back() + 1);
  if (index == out.index && !out.image.empty()) return true;  // still the same frame
  if (!load(i)) return false;
  current_.copyTo(out.image);
  out.t = times_[i] + static_cast<double>(cycle) * pass_;
  out.index = index;
  return true;
}

}  // namespace softservo::cameras
