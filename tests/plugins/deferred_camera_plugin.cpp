// Three cameras that finish their pixels after grab() (DeferredPixels), for
// conformance's `deferred-pixels` check: `deferred_sound` keeps the contract
// and passes every camera check; `broken_unfinished` leaves the pixels
// unfinished by finish_pixels() (they are drawn by the next grab() only),
// and `broken_late_index` gives the frame's index and time only when the
// pixels are finished. The two broken ones fail `deferred-pixels` and no
// other check: without deferring, all three are the same sound camera.
#include <softservo/deferred_pixels.hpp>
#include <softservo/plugin.hpp>

#include <opencv2/core.hpp>

#include <cmath>
#include <utility>

namespace {

using namespace softservo;

enum class Flaw { None, Unfinished, LateIndex };

// A 64×48 grey test pattern at 30 fps: a bright bar that moves with the index.
template <Flaw flaw>
class PatternCamera final : public Camera, public DeferredPixels {
 public:
  explicit PatternCamera(const Context&) {}
  void start() override {}
  bool grab(double t, Frame& out) override {
    if (pending_ >= 0 && flaw == Flaw::Unfinished) draw();  // the flaw: finished only now
    const auto index = static_cast<std::int64_t>(std::floor(t * 30.0 + 1e-9));
    if (index != shown_) {
      shown_ = index;
      image_.create(kH, kW, CV_8UC1);
      pending_ = index;
      if (!defer_) draw();
    }
    out.image = image_;
    if (flaw != Flaw::LateIndex || pending_ < 0)
      stamp(out);
    else
      out_ = &out;  // the flaw: index and time only when the pixels are done
    return true;
  }
  int width() const override { return kW; }
  int height() const override { return kH; }
  void defer_pixels(bool on) override {
    if (!on) finish_pixels();
    defer_ = on;
  }
  void finish_pixels() noexcept override {
    if (pending_ < 0 || flaw == Flaw::Unfinished) return;
    draw();
    if (out_) stamp(*std::exchange(out_, nullptr));
  }

 private:
  static constexpr int kW = 64, kH = 48;
  void draw() {
    image_.setTo(40);
    image_.col(static_cast<int>(pending_ % kW)).setTo(230);
    pending_ = -1;
  }
  void stamp(Frame& out) const {
    out.index = shown_;
    out.t = static_cast<double>(shown_) / 30.0;
  }
  cv::Mat image_;
  std::int64_t shown_ = -1, pending_ = -1;  // pending: the index whose pixels are not drawn yet
  Frame* out_ = nullptr;
  bool defer_ = false;
};

}  // namespace

SOFTSERVO_PLUGIN(deferred_camera_plugin,
                 softservo::describe<PatternCamera<Flaw::None>>("deferred_sound", "1.0.0",
                                                                "test pattern camera whose pixels may be finished "
                                                                "after grab()",
                                                                {}),
                 softservo::describe<PatternCamera<Flaw::Unfinished>>(
                     "broken_unfinished", "1.0.0", "deferred test pattern that finish_pixels() does not finish", {}),
                 softservo::describe<PatternCamera<Flaw::LateIndex>>(
                     "broken_late_index", "1.0.0", "deferred test pattern whose index comes with its pixels", {}))
