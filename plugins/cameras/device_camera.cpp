#include "device_camera.hpp"

#include <softservo/settings.hpp>

#include "softservo/error.hpp"

#include <cctype>
#include <filesystem>

namespace softservo::cameras {

int device_index(const std::string& device) {
  std::string digits = device;
  const std::string prefix = "/dev/video";
  if (digits.rfind(prefix, 0) == 0) digits = digits.substr(prefix.size());
  if (digits.empty() || digits.size() > 4) return -1;
  for (char c : digits)
    if (!std::isdigit(static_cast<unsigned char>(c))) return -1;
  return std::stoi(digits);
}

namespace {

struct DeviceSettings {
  std::string device;
  int width;
  int height;
  double fps;
  double timeout;

  static const SettingsSpec<DeviceSettings>& spec() {
    using S = DeviceSettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.field("device", &S::device).def("/dev/video0").doc("V4L2 device: /dev/videoN or the index N");
      s.field("width", &S::width).def(640).range(0, 10000).unit("px").doc("requested width; 0 = the driver's");
      s.field("height", &S::height).def(480).range(0, 10000).unit("px").doc("requested height; 0 = the driver's");
      s.field("fps", &S::fps).def(30.0).at_least(0).unit("Hz").doc("requested frame rate; 0 = the driver's");
      s.field("timeout", &S::timeout)
          .def(1.0)
          .above(0)
          .unit("s")
          .doc(
              "no new frame for this long ends the run (camera unplugged or stalled); also the wait for the "
              "first frame at start()");
      return s;
    }();
    return spec;
  }
};

}  // namespace

std::vector<ParamSpec> DeviceCamera::params() { return DeviceSettings::spec().params(); }

DeviceCamera::DeviceCamera(const Context& ctx) {
  const auto conf = ctx.params.as<DeviceSettings>();
  device_ = conf.device;
  req_width_ = conf.width;
  req_height_ = conf.height;
  req_fps_ = conf.fps;
  timeout_ = conf.timeout;
  if (device_index(device_) < 0 && !std::filesystem::path(device_).is_absolute())
    throw ConfigError("device", "device must be /dev/videoN or an index N, got '" + device_ + "'");
}

DeviceCamera::~DeviceCamera() { stop(); }

void DeviceCamera::stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
  capture_.release();
}

void DeviceCamera::start() {
  stop();
  const int index = device_index(device_);
  const std::string node = index >= 0 ? "/dev/video" + std::to_string(index) : device_;
  if (!std::filesystem::exists(node)) throw Error("device: no camera at " + node);
  const bool opened = index >= 0 ? capture_.open(index, cv::CAP_V4L2) : capture_.open(node, cv::CAP_V4L2);
  if (!opened) throw Error("device: cannot open the camera at " + node + " (busy, or not a capture device)");
  if (req_width_ > 0) capture_.set(cv::CAP_PROP_FRAME_WIDTH, req_width_);
  if (req_height_ > 0) capture_.set(cv::CAP_PROP_FRAME_HEIGHT, req_height_);
  if (req_fps_ > 0) capture_.set(cv::CAP_PROP_FPS, req_fps_);
  // One frame synchronously, so width()/height() are true after start().
  cv::Mat first;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_);
  while (!capture_.read(first) || first.empty())
    if (std::chrono::steady_clock::now() > deadline)
      throw Error("device: the camera at " + node + " delivers no frames");
  width_ = first.cols;
  height_ = first.rows;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    latest_ = first;
    latest_seq_ = 0;
    latest_time_ = std::chrono::steady_clock::now();
  }
  last_new_ = latest_time_;
  failed_ = false;
  running_ = true;
  thread_ = std::thread([this] { run(); });
}

void DeviceCamera::run() {
  cv::Mat buf;
  std::int64_t seq = 0;
  while (running_) {
    if (!capture_.read(buf) || buf.empty()) {
      failed_ = true;
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    buf.copyTo(latest_);  // same size every time: reuses latest_'s buffer
    latest_seq_ = ++seq;
    latest_time_ = std::chrono::steady_clock::now();
  }
}

bool DeviceCamera::grab(double t, Frame& out) {
  const auto now = std::chrono::steady_clock::now();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (latest_seq_ != delivered_seq_) {
      latest_.copyTo(out.image);
      delivered_seq_ = latest_seq_;
      const double age = std::chrono::duration<double>(now - latest_time_).count();
      out.t = std::max(t - age, std::nextafter(last_t_, 1e300));
      last_t_ = out.t;
      out.index = next_index_++;
      last_new_ = now;
      return true;
    }
  }
  if (failed_ || std::chrono::duration<double>(now - last_new_).count() > timeout_) return false;
  return !out.image.empty();
}

}  // namespace softservo::cameras
