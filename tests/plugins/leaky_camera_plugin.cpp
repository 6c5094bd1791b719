// Conformance must fail this camera on `heap-steady` only: a sound 64×48
// grey test pattern at 30 fps, except that every grab keeps a copy of the
// frame it made (a frame history nobody asked for), so the heap grows by
// one frame per call — what an [acquire] call may never do, however much it
// allocates transiently.
#include <softservo/plugin.hpp>

#include <opencv2/core.hpp>

#include <cmath>
#include <vector>

namespace {

using namespace softservo;

class LeakyCamera final : public Camera {
 public:
  explicit LeakyCamera(const Context&) {}
  void start() override { image_ = cv::Mat(kH, kW, CV_8UC1, cv::Scalar(128)); }
  bool grab(double t, Frame& out) override {
    const auto index = static_cast<std::int64_t>(std::floor(t * 30.0 + 1e-9));
    if (index == out.index) return true;
    image_.copyTo(out.image);
    out.image.at<unsigned char>(0, static_cast<int>(index % kW)) = 255;
    out.t = static_cast<double>(index) / 30.0;
    out.index = index;
    history_.push_back(out.image.clone());  // the bug: grows with every new frame
    return true;
  }
  int width() const override { return kW; }
  int height() const override { return kH; }

 private:
  static constexpr int kW = 64, kH = 48;
  cv::Mat image_;
  std::vector<cv::Mat> history_;
};

}  // namespace

SOFTSERVO_PLUGIN(leaky_camera_plugin,
                 softservo::describe<LeakyCamera>("broken_leaky", "1.0.0",
                                                  "test pattern camera that keeps every frame it made", {}))
