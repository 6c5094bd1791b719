// Camera checks: frames of the declared size and type, with strictly
// increasing timestamps; a heap that stays steady; and, for a camera that can
// finish its pixels after grab() (DeferredPixels), deferred frames that are
// the frames it gives without deferring. A camera whose device or source is
// absent is skipped with the reason — never counted as a pass.
#include "kit.hpp"

#include "softservo/conformance/allocation_counter.hpp"
#include "softservo/deferred_pixels.hpp"

#include <opencv2/core.hpp>

#include <chrono>
#include <thread>

namespace softservo::conformance::detail {

namespace {

void check_frames(const ComponentInfo& info, const Shape&, const Options& opt, Reporter& r) {
  std::string error;
  auto ctx = make_context(info, configured_params(info, 0, opt), 0, 0, opt.seed);
  auto cam = make_as<Camera>(info, ctx, error);
  if (!cam) {
    r.skip("frames", "skipped: source absent (" + error + ")");
    return;
  }
  try {
    cam->start();
  } catch (const std::exception& e) {
    r.skip("frames", std::string("skipped: device or source absent (") + e.what() + ")");
    r.skip("timestamps", "skipped: no frames without a source");
    return;
  }
  const int w = cam->width(), h = cam->height();
  Frame f;
  std::string bad;
  int grabbed = 0, distinct = 0;
  std::int64_t last_index = -1;
  double last_t = -1e300;
  std::string time_problem;
  // 30 grabs at once; a live source (a device, a ROS topic) delivers in
  // wall time, so it is then given up to 2 s more, grabbed every 10 ms.
  const auto live_until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  for (int k = 0; k < 30 || (distinct < 2 && std::chrono::steady_clock::now() < live_until); ++k) {
    if (k >= 30) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const double t = k * 0.05;
    if (!cam->grab(t, f)) break;
    ++grabbed;
    if (f.image.empty())
      bad = "an empty image";
    else if (f.image.cols != w || f.image.rows != h)
      bad = fmt::format("a {}×{} image (declared {}×{})", f.image.cols, f.image.rows, w, h);
    else if (f.image.type() != CV_8UC1 && f.image.type() != CV_8UC3)
      bad = fmt::format("OpenCV type {} (not 8-bit grey or BGR)", f.image.type());
    if (f.index != last_index) {
      if (f.index < last_index)
        time_problem = fmt::format("index went back from {} to {}", last_index, f.index);
      else if (!(f.t > last_t) && distinct > 0)
        time_problem = fmt::format("frame {} at t = {} s is not after frame {} at {} s", f.index, num(f.t), last_index,
                                   num(last_t));
      ++distinct;
      last_index = f.index;
      last_t = f.t;
    }
    if (!bad.empty()) break;
  }
  r.verdict(bad.empty() && grabbed > 0, "frames",
            bad.empty() ? fmt::format("{} grabs, {} distinct frames, {}×{} {}", grabbed, distinct, w, h,
                                      f.image.channels() == 3 ? "BGR" : "grey")
                        : "grabbed " + bad,
            fmt::format("8-bit grey or BGR frames of the declared {}×{}", w, h));
  r.verdict(
      time_problem.empty() && distinct >= 2, "timestamps",
      time_problem.empty() ? fmt::format("{} distinct frames with increasing index and time", distinct) : time_problem,
      "at least 2 frames; time strictly increasing with the index");
}

void check_camera_heap_steady(const ComponentInfo& info, const Shape&, const Options& opt, Reporter& r) {
  if (!allocation_counter_ready(r, "heap-steady")) return;
  std::string error;
  auto cam = make_as<Camera>(info, make_context(info, configured_params(info, 0, opt), 0, 0, opt.seed), error);
  if (!cam) return r.skip("heap-steady", "skipped: source absent (" + error + ")");
  try {
    cam->start();
  } catch (const std::exception& e) {
    return r.skip("heap-steady", std::string("skipped: device or source absent (") + e.what() + ")");
  }
  // The rule holds once the frame size is stable: two grabs first.
  Frame f;
  Vector log_buffer(static_cast<Eigen::Index>(cam->log_columns().size()));
  for (int k = 0; k < 2; ++k) cam->grab(k * 0.05, f);
  cam->log_values(log_buffer);
  int grabs = 0;
  auto round = [&](int from, int to) {
    return count_allocations([&] {
      for (int k = from; k < to; ++k, ++grabs) {
        if (!cam->grab(k * 0.05, f)) break;
        cam->log_values(log_buffer);
      }
    });
  };
  const AllocationCount first = round(2, 16);
  const AllocationCount second = round(16, 30);
  report_acquisition_heap(r, "heap-steady", fmt::format("{} grab and log_values calls after the first two", grabs),
                          first, second);
}

bool same_frame(const Frame& a, const Frame& b) {
  return a.index == b.index && a.t == b.t && a.image.size() == b.image.size() && a.image.type() == b.image.type() &&
         (a.image.empty() || cv::norm(a.image, b.image, cv::NORM_INF) == 0);
}

// Deferred (softservo/deferred_pixels.hpp): index, time, size and type are
// final when grab() returns; after finish_pixels() (called twice: harmless)
// the pixels are those of the same camera's finished frame at that time.
// The pixels are compared when the source is reproducible (two instances
// that do not defer give the same frames: a file, a simulation), not for a
// live one.
void check_deferred_pixels(const ComponentInfo& info, const Shape&, const Options& opt, Reporter& r) {
  const char* name = "deferred-pixels";
  std::string error;
  auto make = [&] {
    return make_as<Camera>(info, make_context(info, configured_params(info, 0, opt), 0, 0, opt.seed), error);
  };
  auto cam = make();
  if (!cam) return r.skip(name, "skipped: source absent (" + error + ")");
  auto* deferred = dynamic_cast<DeferredPixels*>(cam.get());
  if (!deferred) return r.skip(name, "skipped: not a DeferredPixels camera (every grab() returns a finished frame)");
  auto plain = make(), again = make();
  if (!plain || !again) return r.fail(name, "a second and third instance do not construct: " + error, "constructs");
  try {
    cam->start();
    plain->start();
    again->start();
  } catch (const std::exception& e) {
    return r.skip(name, std::string("skipped: device or source absent, or not three at once (") + e.what() + ")");
  }
  const int w = cam->width(), h = cam->height();
  deferred->defer_pixels(true);
  Frame fd, fp, fa;
  std::string bad;
  int grabs = 0, compared = 0;
  bool reproducible = true;
  for (int k = 0; k < 30 && bad.empty(); ++k) {
    const double t = k * 0.05;
    const bool ok_d = cam->grab(t, fd), ok_p = plain->grab(t, fp), ok_a = again->grab(t, fa);
    if (!ok_d || !ok_p) {
      if (ok_d != ok_p) bad = fmt::format("at t = {} s grab() returned {} deferred, {} not", num(t), ok_d, ok_p);
      break;
    }
    ++grabs;
    if (fd.image.cols != w || fd.image.rows != h || (fd.image.type() != CV_8UC1 && fd.image.type() != CV_8UC3))
      bad =
          fmt::format("a deferred grab() returned a {}×{} image of OpenCV type {} (declared {}×{}, 8-bit grey or BGR)",
                      fd.image.cols, fd.image.rows, fd.image.type(), w, h);
    else if (fd.index != fp.index || fd.t != fp.t)
      bad = fmt::format(
          "at t = {} s a deferred grab() returned frame {} at {} s, a finished one frame {} at {} s "
          "(index and time must be final at grab())",
          num(t), fd.index, num(fd.t), fp.index, num(fp.t));
    deferred->finish_pixels();
    deferred->finish_pixels();
    if (!ok_a || !same_frame(fp, fa)) reproducible = false;
    if (!bad.empty() || !reproducible) continue;
    if (!same_frame(fd, fp))
      bad = fmt::format("frame {}: after finish_pixels() its pixels differ from the same camera's finished frame",
                        fd.index);
    ++compared;
  }
  deferred->defer_pixels(false);
  if (bad.empty() && grabs == 0) bad = "no frame";
  r.verdict(bad.empty(), name,
            bad.empty() ? fmt::format("{} deferred grabs: index, time, size and type final at grab(); {}", grabs,
                                      reproducible ? fmt::format("pixels after finish_pixels() equal to finished "
                                                                 "frames ({} compared)",
                                                                 compared)
                                                   : std::string("pixels not compared (two instances of the source "
                                                                 "give different frames: a live source)"))
                        : bad,
            "index, time, size and type final at grab(); after finish_pixels() the pixels of a finished frame");
}

}  // namespace

std::vector<Check> camera_checks() {
  return {
      {"frames", "frames are 8-bit grey or BGR images of the declared size", check_frames, "timestamps",
       "at least 2 distinct frames, time strictly increasing with the index"},
      {"heap-steady",
       "grab and log_values return every heap byte they take once the frame size is stable ([acquire]: malloc "
       "level, no net growth)",
       check_camera_heap_steady},
      {"deferred-pixels",
       "a DeferredPixels camera, deferring, gives the frames it gives without: index, time, size and type at "
       "grab(), the pixels after finish_pixels()",
       check_deferred_pixels},
  };
}

}  // namespace softservo::conformance::detail
