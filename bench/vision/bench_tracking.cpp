// Tracking cost per frame at 640×480 for k = 1, 5, 20 points: the
// `lucas_kanade` tracker (by default, and with its checks off one by one)
// next to bare cv::calcOpticalFlowPyrLK calls on the same frames with the
// same window, levels and criteria — one call, and the forward + backward
// pair of OpenCV's own forward-backward check — and the `markers` tracker.
// Each plugin configuration is compared with the bare code doing the same
// LK work. Then the `contour` tracker on rendered footage (bench_contour.hpp).
// Printed, never asserted.
#include "bench_contour.hpp"
#include "lucas_kanade.hpp"
#include "markers.hpp"

#include "softservo/camera.hpp"

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

using namespace softservo;
using clk = std::chrono::steady_clock;

namespace {

Context context_for(const std::vector<ParamSpec>& specs, const std::map<std::string, Value>& over) {
  Context ctx;
  for (const auto& s : specs)
    if (s.default_value()) ctx.params.set(s.name(), *s.default_value());
  for (const auto& [k, v] : over) ctx.params.set(k, v);
  return ctx;
}

// A textured scene with k dark dots on a grid, moved by a sub-pixel circle
// per frame (about 1 px/frame, like the sponge at 30 fps).
std::vector<cv::Mat> footage(int k, int frames, std::vector<cv::Point2f>& initial) {
  cv::RNG rng(1);
  cv::Mat coarse(90, 120, CV_32F), tex;
  rng.fill(coarse, cv::RNG::UNIFORM, 110, 210);
  cv::resize(coarse, tex, cv::Size(800, 600), 0, 0, cv::INTER_CUBIC);
  tex.convertTo(tex, CV_8U);
  initial.clear();
  const int cols = k <= 5 ? k : 5;
  for (int i = 0; i < k; ++i) {
    const cv::Point2f p(180.f + 100.f * (i % cols), 140.f + 70.f * (i / cols));
    initial.push_back(p);
    cv::circle(tex, cv::Point(cvRound(p.x * 16) + 80 * 16, cvRound(p.y * 16) + 60 * 16), 4 * 16, cv::Scalar(25), -1,
               cv::LINE_AA, 4);
  }
  std::vector<cv::Mat> out;
  for (int n = 0; n < frames; ++n) {
    const double a = n * 0.15;
    cv::Mat A = (cv::Mat_<double>(2, 3) << 1, 0, -80 + 6 * std::cos(a), 0, 1, -60 + 6 * std::sin(a));
    cv::Mat f;
    cv::warpAffine(tex, f, A, cv::Size(640, 480), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP);
    out.push_back(f);
  }
  for (auto& p : initial) p += cv::Point2f(6, 0);  // frame 0 offset
  return out;
}

template <class F>
double per_frame_us(int frames, F&& step) {
  const auto t0 = clk::now();
  for (int n = 1; n < frames; ++n) step(n);
  return std::chrono::duration<double, std::micro>(clk::now() - t0).count() / (frames - 1);
}

}  // namespace

int main() {
  const int frames = 200, reps = 3;
  std::printf("tracking cost per frame, 640x480 grey, window 21, 3 levels, %d frames (best of %d), us\n", frames, reps);
  std::printf("%4s %8s %8s | %8s %8s %8s %8s | %11s %11s %10s %8s | %8s\n", "k", "bare", "bare+FB", "plugin", "no-FB",
              "FB-only", "min", "plugin/bare", "plugin/b+FB", "no-FB/bare", "min/bare", "markers");
  const std::vector<std::pair<const char*, std::map<std::string, Value>>> variants = {
      {"plugin", {}},  // the default configuration
      {"no-FB", {{"fb_threshold", 0.0}}},
      // The forward-backward check alone: what a hand-written loop with
      // OpenCV's lk_track sample's check does.
      {"FB-only", {{"refine", std::string("none")}, {"min_similarity", -1.0}, {"reseed", false}}},
      {"min", {{"fb_threshold", 0.0}, {"refine", std::string("none")}, {"min_similarity", -1.0}, {"reseed", false}}},
  };
  double lk_at_20 = 0.0;
  for (int k : {1, 5, 20}) {
    std::vector<cv::Point2f> init;
    const auto imgs = footage(k, frames, init);
    Rows initial;
    for (const auto& p : init) initial.push_back({p.x, p.y});

    double bare = 1e300, bare_fb = 1e300, markers = 1e300;
    std::vector<double> plugin(variants.size(), 1e300);
    const cv::TermCriteria crit(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
    for (int r = 0; r < reps; ++r) {
      // Bare: what a hand-written loop would do, one call per frame.
      std::vector<cv::Point2f> prev = init, next, back;
      std::vector<uchar> status, back_status;
      std::vector<float> err, back_err;
      bare =
          std::min(bare, per_frame_us(frames, [&](int n) {
                     cv::calcOpticalFlowPyrLK(imgs[n - 1], imgs[n], prev, next, status, err, cv::Size(21, 21), 3, crit);
                     std::swap(prev, next);
                   }));
      // Bare with OpenCV's own forward-backward check (samples/python/lk_track.py):
      // track forward, track the result back, keep points that return within 0.5 px.
      prev = init;
      bare_fb =
          std::min(bare_fb, per_frame_us(frames, [&](int n) {
                     cv::calcOpticalFlowPyrLK(imgs[n - 1], imgs[n], prev, next, status, err, cv::Size(21, 21), 3, crit);
                     cv::calcOpticalFlowPyrLK(imgs[n], imgs[n - 1], next, back, back_status, back_err, cv::Size(21, 21),
                                              3, crit);
                     for (std::size_t j = 0; j < next.size(); ++j)
                       status[j] = status[j] && cv::norm(back[j] - prev[j]) < 0.5;
                     std::swap(prev, next);
                   }));

      auto run_tracker = [&](Tracker& tr) {
        PointSet s;
        const Eigen::VectorXd x = Eigen::VectorXd::Zero(0);
        const TrackContext ctx{0.0, x};
        Frame f{imgs[0], 0.0, 0};
        tr.init(&f, ctx, s);
        return per_frame_us(frames, [&](int n) {
          Frame g{imgs[n], n / 30.0, n};
          tr.track(&g, ctx, s);
        });
      };
      for (std::size_t v = 0; v < variants.size(); ++v) {
        auto over = variants[v].second;
        over["initial_points"] = initial;
        trackers::LucasKanadeTracker tr(context_for(trackers::LucasKanadeTracker::params(), over));
        plugin[v] = std::min(plugin[v], run_tracker(tr));
      }
      {
        trackers::MarkerTracker tr(context_for(trackers::MarkerTracker::params(), {{"initial_points", initial}}));
        markers = std::min(markers, run_tracker(tr));
      }
    }
    if (k == 20) lk_at_20 = plugin[0];
    std::printf("%4d %8.1f %8.1f | %8.1f %8.1f %8.1f %8.1f | %11.3f %11.3f %10.3f %8.3f | %8.1f\n", k, bare, bare_fb,
                plugin[0], plugin[1], plugin[2], plugin[3], plugin[0] / bare, plugin[0] / bare_fb, plugin[1] / bare,
                plugin[3] / bare, markers);
  }
  std::printf(
      "bare = one cv::calcOpticalFlowPyrLK call per frame on the images; bare+FB = forward and backward calls, as\n"
      "OpenCV's lk_track sample checks its tracks. plugin = lucas_kanade as configured by default (forward-backward\n"
      "check, centroid refinement, appearance check); no-FB = fb_threshold 0; FB-only = the check without refinement\n"
      "or appearance; min = everything off. The plugin builds each frame's pyramid once and reuses it as the next\n"
      "frame's previous one; the bare calls build both on every call.\n");
  print_contour_costs(lk_at_20);
  return 0;
}
