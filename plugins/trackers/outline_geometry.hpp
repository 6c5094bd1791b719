// outline_geometry.hpp — plane geometry of object outlines, shared by the
// `contour` tracker and the simulator's true outline (`sim.outline`), so
// that both order and sample an outline the same way:
//
//   * orientation: counter-clockwise on screen (image v points down), i.e.
//     a positive screen_area();
//   * a closed outline is sampled at N points equally spaced by arc length
//     from a start position (Polyline::resample);
//   * an open outline (a rod, a beam) is its centre line: N points equally
//     spaced by arc length from one end to the other. Its two ends are
//     where the line, continued along its tangent, leaves the outline; they
//     cut the outline into two sides, and the line is the midpoint of the
//     two sides walked from one end to the other at the same fraction of
//     their lengths (CentreLine).
//
// Every function works on caller-provided storage: once the vectors have
// their capacity (reserve() at init), nothing allocates, so the tracker
// keeps the [acquire] rule (no net heap growth).
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cstdint>
#include <utility>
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
  // Every crossing of the whole line o + t·d (t of either sign) with a
  // closed polyline, as (t, segment), sorted by t: consecutive pairs bound
  // the stretches of the line inside it. `out` is cleared first.
  void line_crossings(const Point& o, const Point& d, std::vector<std::pair<double, int>>& out) const;
  // The stretch [t0, t1] of that line inside the polyline that holds t = 0,
  // or the one nearest to it when o is outside, and the segments at its
  // ends; false when the line misses it. `scratch` holds the crossings.
  bool chord(const Point& o, const Point& d, std::vector<std::pair<double, int>>& scratch, double& t0, int& s0,
             double& t1, int& s1) const;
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
// followed from a previous line (warm start) or, at first, from the two
// sides of the outline between the ends of its principal axis.
//
// Two constructions, each where it is right: pairing the two sides by the
// fraction of their lengths is exact on a straight or uniformly bent band
// and cannot diverge, so it starts the line; but it is global (a notch at
// one end shifts it all along), so the line is then refined locally: each
// point on the midpoint of the outline's chord along the line's normal,
// except within half a width of an end, where that chord would run into
// the end's cap (there the line runs straight to the end).
class CentreLine {
 public:
  void reserve(int n);
  // A straight line of n points through the outline's centroid along its
  // major axis, ends where that axis meets the outline; its first end is
  // the one nearer to `first_end`. False when the outline has no area or
  // the axis meets nothing.
  bool initialise(const Polyline& outline, int n, const Point& first_end);
  // `iterations` rounds of: the ends where the line, continued along the
  // tangent over its last width (area / length of the band), leaves the
  // outline; every point more than half a width from the ends to the
  // midpoint of the outline's chord along the line's normal (the stretch of
  // the normal line inside the outline that holds the point, or the
  // nearest: a point that strayed outside comes back), the rest on the
  // straight line to its end; then N points equally spaced by arc length. Stops early when no point moves
  // more than `tolerance` px. Returns the last round's largest move.
  double refine(const Polyline& outline, int iterations, double tolerance);
  const Points& points() const { return line_; }
  Points& points() { return line_; }
  // For each point: whether it was placed from a flagged outline segment
  // (its side points', or its end's) in the last round, or an end met
  // nothing.
  const std::vector<std::uint8_t>& touched_flagged() const { return flagged_; }

 private:
  // Where the line leaves the outline beyond its end `end` (0 or 1): the
  // arc position on the outline, the segment; false if nothing is met.
  bool find_end(const Polyline& outline, int end, double band_width, double& position, int& segment);
  // state_ as the midpoints of the outline's two sides between arc
  // positions e0 and e1, walked at the same fraction of their lengths.
  void pair_sides(const Polyline& outline, double e0, double e1);
  // `to` = `from` resampled to fine_count() points equally spaced.
  void respace(const Points& from, Points& to);
  // line_ and flagged_: N points equally spaced along state_.
  void output();
  // The band's mean width: its area over the line's length.
  double band_width(const Polyline& outline);
  // The line is followed at a resolution of its own (4 samples per output
  // point, at least 96), so a few output points do not coarsen it.
  static int fine_count(int n) { return std::max(4 * n, 96); }

  Points line_, state_, fine_, mid_;
  std::vector<std::uint8_t> flagged_, state_flags_, fine_flags_, placed_;
  std::vector<int> segments_;
  Polyline scratch_;
  std::vector<std::pair<double, int>> crossings_;
};

}  // namespace softservo::outline
