#include "outline_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace softservo::outline {

namespace {

double cross(const Point& a, const Point& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

double screen_area(const Points& poly) {
  // Green's theorem with v pointing down: ½ Σ (u_{j+1} v_j − u_j v_{j+1}).
  const std::size_t n = poly.size();
  double twice = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const Point& a = poly[j];
    const Point& b = poly[j + 1 == n ? 0 : j + 1];
    twice += b.x() * a.y() - a.x() * b.y();
  }
  return 0.5 * twice;
}

void make_counter_clockwise(Points& poly, std::vector<std::uint8_t>* flags) {
  if (screen_area(poly) >= 0) return;
  std::reverse(poly.begin(), poly.end());
  if (flags && flags->size() == poly.size()) std::reverse(flags->begin(), flags->end());
}

Point area_centroid(const Points& poly) {
  const std::size_t n = poly.size();
  if (n == 0) return Point::Zero();
  const Point o = poly.front();  // about the first vertex: no cancellation
  double A = 0, cu = 0, cv = 0;
  Point mean = Point::Zero();
  for (std::size_t j = 0; j < n; ++j) {
    const Point a = poly[j] - o, b = poly[j + 1 == n ? 0 : j + 1] - o;
    const double w = b.x() * a.y() - a.x() * b.y();
    A += w;
    cu += (a.x() + b.x()) * w;
    cv += (a.y() + b.y()) * w;
    mean += poly[j];
  }
  if (!(std::fabs(A) > 1e-12)) return mean / static_cast<double>(n);
  return o + Point(cu / (3 * A), cv / (3 * A));
}

// ---------------------------------------------------------------- Polyline

void Polyline::reserve(std::size_t n) {
  pts_.reserve(n);
  cum_.reserve(n + 1);
  flags_.reserve(n);
}

void Polyline::assign(const Points& pts, bool closed, const std::vector<std::uint8_t>* flags) {
  closed_ = closed;
  pts_.assign(pts.begin(), pts.end());
  if (flags && flags->size() == pts.size())
    flags_.assign(flags->begin(), flags->end());
  else
    flags_.assign(pts.size(), 0);
  cum_.clear();
  if (pts_.empty()) return;
  cum_.push_back(0.0);
  for (int i = 0; i < segment_count(); ++i) cum_.push_back(cum_.back() + (segment_end(i) - segment_start(i)).norm());
}

bool Polyline::segment_flagged(int i) const {
  const int j = i + 1 == size() ? 0 : i + 1;
  return flags_[static_cast<std::size_t>(i)] != 0 || flags_[static_cast<std::size_t>(j)] != 0;
}

int Polyline::locate(double s) const {
  // The last vertex position <= s, as a segment index.
  const auto it = std::upper_bound(cum_.begin(), cum_.end(), s);
  int seg = static_cast<int>(it - cum_.begin()) - 1;
  return std::clamp(seg, 0, std::max(0, segment_count() - 1));
}

Point Polyline::at(double s, int* segment) const {
  if (pts_.empty()) return Point::Zero();
  const double L = length();
  if (segment_count() <= 0 || !(L > 0)) {
    if (segment) *segment = 0;
    return pts_.front();
  }
  if (closed_) {
    s = std::fmod(s, L);
    if (s < 0) s += L;
  } else {
    s = std::clamp(s, 0.0, L);
  }
  const int i = locate(s);
  if (segment) *segment = i;
  const double len = cum_[static_cast<std::size_t>(i) + 1] - cum_[static_cast<std::size_t>(i)];
  const double f = len > 0 ? std::clamp((s - cum_[static_cast<std::size_t>(i)]) / len, 0.0, 1.0) : 0.0;
  return segment_start(i) + f * (segment_end(i) - segment_start(i));
}

double Polyline::project(const Point& p, double* dist) const {
  double best = std::numeric_limits<double>::infinity(), pos = 0.0;
  for (int i = 0; i < segment_count(); ++i) {
    const Point a = segment_start(i), ab = segment_end(i) - a;
    const double len2 = ab.squaredNorm();
    const double f = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double d2 = (a + f * ab - p).squaredNorm();
    if (d2 < best) {
      best = d2;
      pos = cum_[static_cast<std::size_t>(i)] + f * std::sqrt(len2);
    }
  }
  if (segment_count() <= 0 && !pts_.empty()) best = (pts_.front() - p).squaredNorm();
  if (dist) *dist = std::sqrt(best);
  return pos;
}

double Polyline::distance(const Point& p) const {
  double d = 0.0;
  project(p, &d);
  return d;
}

bool Polyline::ray(const Point& o, const Point& d, double& t, int& segment) const {
  double best = std::numeric_limits<double>::infinity();
  int found = -1;
  for (int i = 0; i < segment_count(); ++i) {
    const Point a = segment_start(i), ab = segment_end(i) - a;
    const double denom = cross(d, ab);
    if (std::fabs(denom) < 1e-15) continue;  // parallel
    const Point ao = a - o;
    const double ti = cross(ao, ab) / denom;  // along the ray
    const double li = cross(ao, d) / denom;   // along the segment
    if (ti > 1e-9 && li >= 0.0 && li <= 1.0 && ti < best) {
      best = ti;
      found = i;
    }
  }
  if (found < 0) return false;
  t = best;
  segment = found;
  return true;
}

double Polyline::default_start() const {
  const Point c = area_centroid(pts_);
  double t = 0.0;
  int seg = 0;
  if (!ray(c, Point(1.0, 0.0), t, seg)) return 0.0;
  return project(c + Point(t, 0.0));
}

void Polyline::resample(double start, int N, Point* out, int* segments) const {
  if (N <= 0) return;
  const double L = length();
  for (int i = 0; i < N; ++i) {
    const double s = closed_ ? start + L * i / N : (N == 1 ? 0.0 : L * i / (N - 1));
    int seg = 0;
    out[i] = at(s, &seg);
    if (segments) segments[i] = seg;
  }
}

// -------------------------------------------------------------- CentreLine

void CentreLine::reserve(int n) {
  line_.reserve(static_cast<std::size_t>(n));
  next_.reserve(static_cast<std::size_t>(n));
  flagged_.reserve(static_cast<std::size_t>(n));
  scratch_.reserve(static_cast<std::size_t>(n));
}

bool CentreLine::initialise(const Polyline& outline, int n, const Point& first_end) {
  // Centroid and second moments of the outline polygon (Green's theorem).
  const Points& P = outline.points();
  const std::size_t m = P.size();
  if (m < 3 || n < 2) return false;
  const Point o = P.front();  // moments about the first vertex: no cancellation
  double A = 0, cu = 0, cv = 0, uu = 0, vv = 0, uv = 0;
  for (std::size_t j = 0; j < m; ++j) {
    const Point a = P[j] - o, b = P[j + 1 == m ? 0 : j + 1] - o;
    const double w = b.x() * a.y() - a.x() * b.y();
    A += w;
    cu += (a.x() + b.x()) * w;
    cv += (a.y() + b.y()) * w;
    uu += (a.x() * a.x() + a.x() * b.x() + b.x() * b.x()) * w;
    vv += (a.y() * a.y() + a.y() * b.y() + b.y() * b.y()) * w;
    uv += (a.x() * b.y() + 2 * a.x() * a.y() + 2 * b.x() * b.y() + b.x() * a.y()) * w;
  }
  if (!(std::fabs(A) > 1e-9)) return false;
  cu /= 3 * A;
  cv /= 3 * A;
  const double muu = uu / (6 * A) - cu * cu, mvv = vv / (6 * A) - cv * cv, muv = uv / (12 * A) - cu * cv;
  const double theta = 0.5 * std::atan2(2 * muv, muu - mvv);
  const Point c = o + Point(cu, cv), e(std::cos(theta), std::sin(theta));
  double t1 = 0, t2 = 0;
  int s1 = 0, s2 = 0;
  if (!outline.ray(c, e, t1, s1) || !outline.ray(c, -e, t2, s2)) return false;
  Point a = c + t1 * e, b = c - t2 * e;
  if ((b - first_end).norm() < (a - first_end).norm()) std::swap(a, b);
  line_.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) line_[static_cast<std::size_t>(i)] = a + (b - a) * (static_cast<double>(i) / (n - 1));
  flagged_.assign(static_cast<std::size_t>(n), 0);
  return true;
}

double CentreLine::refine(const Polyline& outline, int iterations, double tolerance) {
  const int n = static_cast<int>(line_.size());
  double moved = 0.0;
  if (n < 2) return moved;
  flagged_.assign(static_cast<std::size_t>(n), 0);
  for (int it = 0; it < iterations; ++it) {
    next_.assign(line_.begin(), line_.end());
    std::fill(flagged_.begin(), flagged_.end(), std::uint8_t{0});
    for (int i = 1; i + 1 < n; ++i) {
      Point tau = line_[static_cast<std::size_t>(i + 1)] - line_[static_cast<std::size_t>(i - 1)];
      if (!(tau.norm() > 1e-12)) continue;
      tau.normalize();
      const Point nrm(-tau.y(), tau.x());
      double ta = 0, tb = 0;
      int sa = 0, sb = 0;
      const Point& p = line_[static_cast<std::size_t>(i)];
      if (outline.ray(p, nrm, ta, sa) && outline.ray(p, -nrm, tb, sb)) {
        next_[static_cast<std::size_t>(i)] = p + nrm * (0.5 * (ta - tb));
        flagged_[static_cast<std::size_t>(i)] = outline.segment_flagged(sa) || outline.segment_flagged(sb);
      } else {
        flagged_[static_cast<std::size_t>(i)] = 1;
      }
    }
    // The ends: the line continued along its tangent, from the next point in.
    for (int end = 0; end < 2; ++end) {
      const int i = end == 0 ? 0 : n - 1, inner = end == 0 ? 1 : n - 2;
      Point tau = line_[static_cast<std::size_t>(i)] - line_[static_cast<std::size_t>(inner)];
      if (!(tau.norm() > 1e-12)) continue;
      tau.normalize();
      double t = 0;
      int seg = 0;
      const Point& from = line_[static_cast<std::size_t>(inner)];
      if (outline.ray(from, tau, t, seg)) {
        next_[static_cast<std::size_t>(i)] = from + t * tau;
        flagged_[static_cast<std::size_t>(i)] = outline.segment_flagged(seg);
      } else {
        flagged_[static_cast<std::size_t>(i)] = 1;
      }
    }
    // Equal spacing again (the chords slide the points along the line).
    scratch_.assign(next_, false);
    moved = 0.0;
    for (int i = 0; i < n; ++i) {
      const Point q = scratch_.at(scratch_.length() * i / (n - 1));
      moved = std::max(moved, (q - line_[static_cast<std::size_t>(i)]).norm());
      line_[static_cast<std::size_t>(i)] = q;
    }
    if (moved <= tolerance) break;
  }
  return moved;
}

}  // namespace softservo::outline
