// contour.hpp — the `contour` tracker: N ordered points on the outline of
// the object (closed), or on its centre line (open: a rod, a beam, a
// cable), from every new frame. No markers needed: the object is segmented
// from a plain, contrasting backdrop.
//
// Per new frame:
//   1. segmentation (segmentation.hpp): one channel thresholded (Otsu's
//      threshold of the first frame, or a given one), opened and closed;
//   2. the object is the largest external contour of the mask (the one
//      holding the last outline's centroid, while it is big enough), filled
//      (holes: pores, dots, do not matter);
//   3. its outline, sub-pixel: the 0.5 iso-line of the filled mask blurred
//      by a Gaussian of σ = `smooth` px, traced by marching squares
//      (iso_contour.hpp), counter-clockwise on screen;
//   4. occlusion: each outline vertex looks `probe` px outwards. Backdrop
//      there, or the object itself (a concave bend): the vertex is the
//      object's own edge. Anything else (a gripper, an arm) means the edge
//      is the occluder's, not the object's: the vertex is occluded (and so
//      are its neighbours within `probe` + 2σ px along the outline, where
//      the blur still feels the occluder). Within `border` px of the image
//      edge it is cut by the image: invalid whatever the mode;
//   5. closed: N points equally spaced by arc length, from a start that
//      stays on the same material point:
//        start = "alignment": the first frame starts at the outline point
//          nearest `anchor` (default: where the ray from the centroid
//          towards +u meets the outline); then each frame the start is the
//          arc position that best aligns the N new points with the last
//          frame's (least squares over a shift of ±1.5 spacings, refined by
//          a parabola): no jumps, and no marker on the object;
//        start = "dot": the outline point nearest a dark dot on the object
//          (below `dot_threshold` in grey; at the first frame the one
//          nearest `anchor`, or without one the dot nearest the default
//          start anywhere on the object; then followed within `dot_gate`
//          px): a material reference that does not drift; while the dot is
//          unseen, alignment;
//      open: the centre line (outline_geometry.hpp), refined from the last
//      frame's by `iterations` rounds, from the end nearest `anchor`
//      (default: the end of smaller u) to the other;
//   6. validity: a point is invalid where it lies on (closed) or was placed
//      from (open: its chord's ends) an occluded or cut stretch. With
//      occlusion = "bridge" an occluded stretch is replaced by the straight
//      chord between its visible ends before sampling, and points on it are
//      valid (for an occluder rigidly holding the object, whose image the
//      outline then includes); cut stretches stay invalid.
// A frame with no object (nothing above min_area) leaves every point
// invalid at its last position; the next good frame resumes.
//
// Cost at 640 × 480 (bench_vision_tracking): about 2 ms per frame for a
// closed outline, 5 ms for a centre line (5 refinement rounds), whatever N;
// no net heap growth: OpenCV's contour search allocates and frees within
// the call (the [acquire] rule), the rest reuses what init() reserved.
#pragma once

#include "blob_detector.hpp"
#include "outline_geometry.hpp"
#include "segmentation.hpp"

#include "softservo/settings.hpp"
#include "softservo/tracker.hpp"

#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

namespace softservo::trackers {

// Its parameters, declared once (see `softservo inspect contour`).
struct ContourSettings {
  int count;
  std::string outline;
  std::string channel;
  std::string segment;
  int threshold;
  std::string polarity;
  std::optional<int> backdrop_level;
  double backdrop_tolerance;
  int open_px;
  int close_px;
  int min_area;
  double smooth;
  double probe;
  std::string occlusion;
  int border;
  std::string start;
  std::optional<Doubles> anchor;
  int dot_threshold;
  double dot_gate;
  int iterations;
  static const SettingsSpec<ContourSettings>& spec();
};

class ContourTracker : public Tracker {
 public:
  explicit ContourTracker(const Context& ctx);
  static std::vector<ParamSpec> params();

  void init(const Frame* first, const TrackContext& ctx, PointSet& s) override;
  void track(const Frame* frame, const TrackContext& ctx, PointSet& s) override;
  int point_count() const override { return n_; }
  // occluded: points on occluded stretches (invalid, or valid on a bridge);
  // perimeter: the traced outline's length, px.
  std::vector<std::string> log_columns() const override { return {"occluded", "perimeter"}; }
  void log_values(VectorRef out) const override {
    out[0] = occluded_;
    out[1] = perimeter_;
  }

  // The last traced outline (counter-clockwise, after bridging) and its
  // vertex flags (kOccluded, kCut): for figures and tests.
  const outline::Points& traced_outline() const { return outline_.points(); }
  const Segmentation& segmentation() const { return seg_; }

  static constexpr std::uint8_t kOccluded = 1, kCut = 2;

 private:
  bool find_outline(const cv::Mat& image);  // steps 1-4; false: no object
  int pick_object(const std::vector<std::vector<cv::Point>>& contours) const;
  bool trace_object(const std::vector<std::vector<cv::Point>>& contours, int best);
  void flag_vertices();
  void bridge_occlusions();  // occlusion = "bridge"
  double alignment_start(const outline::Polyline& p) const;
  bool find_dot(const cv::Mat& image, const outline::Point& near, double gate, outline::Point& dot);
  void sample(const cv::Mat& image, bool first);  // step 5-6 into points_, valid_
  void publish(PointSet& s) const;

  ContourSettings settings_;
  std::string who_;
  int n_;
  bool open_, bridge_, dot_start_;
  Segmentation seg_;
  BlobDetector dots_;
  int width_ = 0, height_ = 0;
  std::int64_t last_index_ = -1;
  bool initialised_ = false, have_points_ = false;
  std::size_t max_vertices_ = 0;

  cv::Mat component_, field_, blurred_;  // filled object (0/1), its float copy and blur
  cv::Rect last_roi_;                    // where component_ was drawn last
  outline::Points traced_, bridged_;
  std::vector<std::uint8_t> flags_, bridged_flags_;
  std::vector<std::uint8_t> chord_;  // per outline vertex: the segment from it bridges an occlusion
  outline::Polyline outline_;
  outline::CentreLine line_;
  outline::Point centroid_ = outline::Point::Zero();
  outline::Point dot_ = outline::Point::Zero();
  bool dot_seen_ = false;
  std::vector<Blob> blobs_;

  outline::Points points_, previous_;
  std::vector<int> segments_;
  std::vector<std::uint8_t> valid_, previous_valid_;
  int occluded_ = 0;
  double perimeter_ = 0.0;
};

}  // namespace softservo::trackers
