// lucas_kanade.hpp — the `lucas_kanade` tracker: OpenCV pyramidal Lucas–Kanade
// (the paper, Section V) made safe to feed a controller.
//
// Per new frame, for every point still followed:
//   1. forward LK from the previous frame (pyramids are built once per frame
//      and reused as the next frame's "previous");
//   2. rejection: LK status, minimum eigenvalue of the spatial gradient
//      matrix (`min_eigenvalue`), mean absolute window error (`max_error`),
//      forward–backward distance (`fb_threshold`: track back to the previous
//      frame, the point must land where it started);
//   3. optional sub-pixel refinement (`refine`): cv::cornerSubPix for
//      corner-like features, or the centroid of the dot under the point for
//      marker dots (cornerSubPix is unstable on round dots: their centre
//      repels it); either also removes the slow drift of frame-to-frame LK;
//   4. occlusion checks, for what LK itself follows happily (its window
//      slides onto the occluder or the bare texture): a point that started on
//      a dot must still have a dot under it (with `refine = "centroid"`), and
//      the normalised cross-correlation of the patch around the point with
//      its reference patch must reach `min_similarity`. The reference starts
//      as the init patch and follows slow changes of appearance
//      (`template_update`), not abrupt ones;
//   5. a point closer than `border` px to the image edge is invalid (its
//      patch is cut: it cannot be verified, and it must not be clamped).
// A point that fails stays invalid at its last good position. With `reseed`,
// each new frame looks for a dot (the same detector as `markers`) within
// `reseed_radius` of that position whose patch passes the appearance check,
// and resumes from it.
#pragma once

#include "blob_detector.hpp"
#include "initial_points.hpp"

#include "softservo/tracker.hpp"

#include <opencv2/core.hpp>

#include <vector>

namespace softservo::trackers {

// Its parameters, declared once (see `softservo inspect lucas_kanade`).
struct LucasKanadeSettings {
  int window;
  int levels;
  int max_iterations;
  double epsilon;
  double min_eigenvalue;
  double max_error;
  double fb_threshold;
  std::string refine;
  bool refine_every_frame;
  int subpix_window;
  int template_size;
  double min_similarity;
  double template_update;
  int border;
  bool reseed;
  double reseed_radius;
  InitialPointSettings points;
  BlobSettings blobs;
  static const SettingsSpec<LucasKanadeSettings>& spec();
};

class LucasKanadeTracker : public Tracker {
 public:
  explicit LucasKanadeTracker(const Context& ctx);
  static std::vector<ParamSpec> params();

  void init(const Frame* first, const TrackContext& ctx, PointSet& s) override;
  void track(const Frame* frame, const TrackContext& ctx, PointSet& s) override;
  // Before init(): the count the config fixes (`initial_points` rows, or `count`),
  // or -1 when only the first frame will tell (the host then checks the
  // feature indices after init).
  int point_count() const override { return initialised_ ? static_cast<int>(pts_.size()) : expected_k_; }

 private:
  enum class Refine { None, Corner, Centroid };
  const cv::Mat& grey_of(const Frame& f);
  bool inside(const cv::Point2f& p) const;
  double similarity(const cv::Mat& grey, const cv::Point2f& p, int i);
  // Refines pts in place; found_[j] = 1 where a dot was found (centroid).
  void refine_points(const cv::Mat& grey, std::vector<cv::Point2f>& pts);
  void update_template(int i);
  bool reseed(const cv::Mat& grey, int i);
  void publish(PointSet& s) const;

  LucasKanadeSettings settings_;
  bool initialised_ = false;
  int expected_k_ = -1;
  std::string who_;
  // Options.
  cv::Size win_;
  int levels_;
  cv::TermCriteria criteria_;
  double min_eig_, max_error_, fb_threshold_;
  Refine refine_;
  bool refine_every_frame_;
  int subpix_half_;
  int template_size_;
  double min_similarity_, template_update_;
  int border_;
  bool reseed_;
  double reseed_radius_;

  // State.
  int width_ = 0, height_ = 0;
  std::int64_t last_index_ = -1;
  std::vector<cv::Point2f> pts_;     // last good position of each point
  std::vector<std::uint8_t> valid_;  // 1 = followed
  std::vector<cv::Mat> templates_;   // CV_32F, zero-mean, from init
  std::vector<double> template_norm_;
  std::vector<std::uint8_t> is_dot_;  // the point started on a dot (centroid refinement found one)

  // Scratch, sized at init so track() does not allocate.
  cv::Mat grey_, patch_;
  std::vector<cv::Mat> prev_pyr_, next_pyr_;
  std::vector<int> active_;
  std::vector<cv::Point2f> from_, to_, back_;
  std::vector<std::uint8_t> status_, back_status_;
  std::vector<float> err_, back_err_;
  std::vector<std::uint8_t> found_;
  BlobDetector detector_;
  std::vector<Blob> blobs_;
};

}  // namespace softservo::trackers
