// outline_geometry.hpp — plane geometry of object outlines, shared by the
// `contour` tracker and the simulator's true outline (`sim.outline`), so
// that both order and sample an outline the same way:
//
//   * orientation: counter-clockwise on screen (image v points down), i.e.
//     a positive screen_area();
//   * a closed outline is sampled at N points equally spaced by arc length
//     from a start position (Polyline::resample);
//   * an open outline (a rod, a beam) is its centre line: N points equally
//     spaced by arc length from one end to the other, each interior point
//     the midpoint of the outline's chord along the line's normal there, the
//     two ends where the line, continued along its tangent, meets the
//     outline (CentreLine).
//
// Every function works on caller-provided storage: once the vectors have
// their capacity (reserve() at init), nothing allocates, so the tracker
// keeps the [acquire] rule (no net heap growth).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace softservo::outline {

using Point = Eigen::Vector2d;
using Points = std::vector<Point, Eigen::aligned_allocator<Point>>;

// The signed area of the closed polygon, positive when it runs
// counter-clockwise on screen (v down).
double screen_area(const Points& poly);

// Reverses `poly` (and `flags`, if it has one entry per vertex) when it runs
// clockwise on screen.
void make_counter_clockwise(Points& poly, std::vector<std::uint8_t>* flags = nullptr);

// The centroid of the region the closed polygon bounds (Green's theorem);
// the mean of its vertices when it has no area.
Point area_centroid(const Points& poly);

// A polyline, closed (the last vertex joins the first) or open, with
// arc-length positions. A flag per vertex (e.g. 1 = occluded) marks the
// segments it touches.
class Polyline {
 public:
  // Copies `pts` (and `flags`, one per vertex, or none: all 0).
  void assign(const Points& pts, bool closed, const std::vector<std::uint8_t>* flags = nullptr);
  void reserve(std::size_t n);
  int size() const { return static_cast<int>(pts_.size()); }
  int segment_count() const { return closed_ ? size() : size() - 1; }
  bool closed() const { return closed_; }
  const Points& points() const { return pts_; }
  double length() const { return cum_.empty() ? 0.0 : cum_.back(); }
  // Arc position of vertex i (0 for the first).
  double position(int i) const { return cum_[static_cast<std::size_t>(i)]; }
  // Segment i runs from vertex i to vertex i + 1 (closed: the last to 0).
  Point segment_start(int i) const { return pts_[static_cast<std::size_t>(i)]; }
  Point segment_end(int i) const { return pts_[static_cast<std::size_t>(i + 1 == size() ? 0 : i + 1)]; }
  // Whether either end vertex of segment i is flagged.
  bool segment_flagged(int i) const;

  // The point at arc position s (closed: s modulo length(); open: clamped)
  // and the segment it lies on.
  Point at(double s, int* segment = nullptr) const;
  // The arc position of the point nearest to p; its distance in *dist.
  double project(const Point& p, double* dist = nullptr) const;
  // The nearest crossing of the ray o + t·d, t > 0 (d need not be unit):
  // t and the segment crossed; false when the ray meets nothing.
  bool ray(const Point& o, const Point& d, double& t, int& segment) const;
  // Distance from p to the polyline.
  double distance(const Point& p) const;

  // Where a closed outline starts when nothing says otherwise: the arc
  // position where the ray from its area centroid towards +u meets it (the
  // "3 o'clock" point: the same place on a dense traced outline and on its
  // exact polygon, unlike the rightmost vertex of a vertical edge).
  double default_start() const;

  // N points equally spaced by arc length from position `start` (closed),
  // or from one end to the other (open: `start` ignored, the ends
  // included). out must hold N points; segments, if given, N entries.
  void resample(double start, int N, Point* out, int* segments = nullptr) const;

 private:
  int locate(double s) const;  // segment containing arc position s (0 <= s <= length)
  Points pts_;
  std::vector<double> cum_;  // arc position of each vertex; closed: one more (the whole length)
  std::vector<std::uint8_t> flags_;
  bool closed_ = true;
};

// The centre line of a rod's closed outline (see the top of this file),
// refined by fixed-point iteration from a previous line (warm start) or
// from the outline's principal axis.
class CentreLine {
 public:
  void reserve(int n);
  // A straight line of n points through the outline's centroid along its
  // major axis, ends where that axis meets the outline; its first end is
  // the one nearer to `first_end`. False when the outline has no area or
  // the axis meets nothing.
  bool initialise(const Polyline& outline, int n, const Point& first_end);
  // `iterations` rounds of: each interior point to the midpoint of the
  // outline's chord along the normal, the ends to where the line continued
  // along its tangent meets the outline, then equal spacing by arc length
  // again. Stops early when no point moves more than `tolerance` px.
  // Returns the last round's largest move.
  double refine(const Polyline& outline, int iterations, double tolerance);
  const Points& points() const { return line_; }
  Points& points() { return line_; }
  // For each point: whether a chord (or the end's ray) it was placed by
  // touched a flagged outline segment, or met nothing, in the last round.
  const std::vector<std::uint8_t>& touched_flagged() const { return flagged_; }

 private:
  Points line_, next_;
  std::vector<std::uint8_t> flagged_;
  Polyline scratch_;
};

}  // namespace softservo::outline
