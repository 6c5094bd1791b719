// sim/outline_truth.hpp — `sim.outline`, the ground truth of the `contour`
// tracker: N points on the body's true outline (ElasticWorld::true_outline,
// the exact projected silhouette, grippers ignored), ordered and spaced as
// `contour` orders them (trackers/outline_geometry.hpp):
//
//   outline = "closed": N points equally spaced by arc length, counter-
//     clockwise on screen, from the outline point nearest to marker
//     `start_marker`'s projection (or, with start_marker = -1, the point
//     where the ray from the outline's centroid towards +u meets it) — the
//     `contour` tracker's `start = "dot"` (or its default start);
//   outline = "open": the centre line of the silhouette, N points from the
//     end nearer to `start_marker` (or the end of smaller u) to the other,
//     followed frame to frame from the last one.
//
// A point outside the image is invalid; nothing else is (the grippers do
// not hide the truth). Reads no pixels (PixelFree).
#pragma once

#include "sim/world.hpp"

#include "outline_geometry.hpp"

#include <softservo/deferred_pixels.hpp>
#include <softservo/tracker.hpp>

namespace softservo::sim {

class SimOutline final : public softservo::Tracker, public softservo::PixelFree {
 public:
  static std::vector<softservo::ParamSpec> params();
  explicit SimOutline(const softservo::Context& ctx);
  void init(const softservo::Frame* first, const softservo::TrackContext& ctx, softservo::PointSet& s) override;
  void track(const softservo::Frame* frame, const softservo::TrackContext& ctx, softservo::PointSet& s) override;
  int point_count() const override { return count_; }

 private:
  ElasticWorld& world_;
  int count_;
  bool open_;
  int start_marker_;
  bool line_started_ = false;
  softservo::outline::Points polygon_, points_;
  softservo::outline::Polyline outline_;
  softservo::outline::CentreLine line_;
  std::vector<std::uint8_t> marker_valid_;
  Eigen::VectorXd marker_uv_;
};

}  // namespace softservo::sim
