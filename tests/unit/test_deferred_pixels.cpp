// The host and a camera whose pixels are finished after grab()
// (softservo/deferred_pixels.hpp): it lets the camera defer only while it
// runs the loop, finishes the pixels before every reader (a tracker that is
// not PixelFree, an observer that wants the frame), and never waits when
// nobody reads them.
#include "config/document.hpp"
#include "run/loop.hpp"
#include "softservo/deferred_pixels.hpp"
#include "test_support.hpp"

#include <doctest/doctest.h>

#include <opencv2/core.hpp>

#include <memory>

using namespace softservo;
using namespace softservo::host;

namespace {

// Deferred, a new frame's pixels are 0 until finish_pixels() makes them 255.
class PendingCamera final : public Camera, public DeferredPixels {
 public:
  void start() override {}
  bool grab(double t, Frame& out) override {
    if (index_ < 0 || t >= 0.04 * (index_ + 1) - 1e-9) {  // 25 fps
      ++index_;
      image_.create(48, 64, CV_8UC1);
      image_.setTo(defer_ ? 0 : 255);
      pending_ = defer_;
      frame_t_ = t;
    }
    out.image = image_;
    out.t = frame_t_;
    out.index = index_;
    return true;
  }
  int width() const override { return 64; }
  int height() const override { return 48; }
  void defer_pixels(bool on) override {
    if (!on) finish_pixels();
    defer_ = on;
    ++defer_calls;
  }
  void finish_pixels() noexcept override {
    ++finish_calls;
    if (!pending_) return;
    image_.setTo(255);
    pending_ = false;
    ++finished_late;
  }
  bool deferring() const { return defer_; }

  int defer_calls = 0;
  long finish_calls = 0, finished_late = 0;

 private:
  cv::Mat image_;
  std::int64_t index_ = -1;
  double frame_t_ = 0;
  bool defer_ = false, pending_ = false;
};

bool finished(const Frame* f) { return f && !f->image.empty() && cv::countNonZero(f->image != 255) == 0; }

// The linear tracker's points, but a reader of every frame's pixels.
class ReadingTracker final : public Tracker {
 public:
  explicit ReadingTracker(std::shared_ptr<Tracker> inner) : inner_(std::move(inner)) {}
  void init(const Frame* first, const TrackContext& ctx, PointSet& s) override {
    unfinished += !finished(first);
    inner_->init(first, ctx, s);
  }
  void track(const Frame* frame, const TrackContext& ctx, PointSet& s) override {
    ++tracked;
    unfinished += !finished(frame);
    inner_->track(frame, ctx, s);
  }
  int point_count() const override { return inner_->point_count(); }
  long tracked = 0, unfinished = 0;

 private:
  std::shared_ptr<Tracker> inner_;
};

struct FrameWatcher final : Observer {
  bool wants_frame() const override { return true; }
  void on_cycle(const ObserverView& v) override {
    ++cycles;
    unfinished += !finished(v.frame);
  }
  long cycles = 0, unfinished = 0;
};

struct Setup {
  std::unique_ptr<Registry> registry = softservo::testing::build_registry();
  PipelineConfig cfg;
  Pipeline p;
  std::shared_ptr<PendingCamera> camera = std::make_shared<PendingCamera>();
  Setup() {
    cfg = ConfigDocument::load(softservo::testing::source_path("configs/linear_point_2dof.toml"), {"task.duration=2.0"})
              .resolve(*registry);
    p = Pipeline::build(cfg, *registry);
    p.camera = camera;
  }
};

}  // namespace

TEST_CASE("a PixelFree tracker and no frame reader: the camera defers and is never waited for") {
  Setup s;
  REQUIRE(dynamic_cast<const PixelFree*>(s.p.tracker.get()) != nullptr);  // `linear` reads no pixels
  const RunResult r = run_pipeline(s.p, s.cfg, RunOptions{});
  CHECK(r.cycles > 400);
  CHECK(s.camera->defer_calls == 2);  // on for the loop, off after it
  CHECK_FALSE(s.camera->deferring());
  CHECK(s.camera->finish_calls == 2);   // once when the loop ended, once by defer_pixels(false)
  CHECK(s.camera->finished_late == 1);  // the last frame, when the loop ended
}

TEST_CASE("a tracker that reads pixels is given every frame finished") {
  Setup s;
  auto reader = std::make_shared<ReadingTracker>(s.p.tracker);
  s.p.tracker = reader;
  const RunResult r = run_pipeline(s.p, s.cfg, RunOptions{});
  CHECK(reader->tracked >= r.cycles - 1);
  CHECK(reader->unfinished == 0);
  CHECK(s.camera->finished_late >= 45);  // a new frame every 10 cycles: each finished for the tracker
}

TEST_CASE("an observer that wants the frame sees it finished; one that does not makes nobody wait") {
  for (const bool wants : {true, false}) {
    CAPTURE(wants);
    Setup s;
    struct NoFrame final : Observer {
      void on_cycle(const ObserverView& v) override { saw_frame += v.frame != nullptr; }
      long saw_frame = 0;
    };
    auto blind = std::make_shared<NoFrame>();
    auto watcher = std::make_shared<FrameWatcher>();
    if (wants)
      s.p.observers.push_back(ObserverSlot{"observers[0]", "test", watcher});
    else
      s.p.observers.push_back(ObserverSlot{"observers[0]", "test", blind});
    const RunResult r = run_pipeline(s.p, s.cfg, RunOptions{});
    if (wants) {
      CHECK(watcher->cycles == r.cycles);
      CHECK(watcher->unfinished == 0);
      CHECK(s.camera->finished_late >= 45);
    } else {
      CHECK(blind->saw_frame == 0);
      CHECK(s.camera->finished_late == 1);
    }
  }
}
