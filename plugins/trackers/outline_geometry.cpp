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

void Polyline::line_crossings(const Point& o, const Point& d, std::vector<std::pair<double, int>>& out) const {
  out.clear();
  for (int i = 0; i < segment_count(); ++i) {
    const Point a = segment_start(i), ab = segment_end(i) - a;
    const double denom = cross(d, ab);
    if (std::fabs(denom) < 1e-15) continue;
    const Point ao = a - o;
    const double li = cross(ao, d) / denom;
    // Half-open on the segment, so a line through a vertex crosses once.
    if (li >= 0.0 && li < 1.0) out.emplace_back(cross(ao, ab) / denom, i);
  }
  std::sort(out.begin(), out.end());
}

bool Polyline::chord(const Point& o, const Point& d, std::vector<std::pair<double, int>>& scratch, double& t0, int& s0,
                     double& t1, int& s1) const {
  line_crossings(o, d, scratch);
  const std::size_t n = scratch.size();
  if (n < 2) return false;
  double best = std::numeric_limits<double>::infinity();
  bool found = false;
  // Crossings alternate entering and leaving: pairs (0, 1), (2, 3), ...
  for (std::size_t k = 0; k + 1 < n; k += 2) {
    const double a = scratch[k].first, b = scratch[k + 1].first;
    const double gap = a > 0 ? a : (b < 0 ? -b : 0.0);
    if (gap < best) {
      best = gap;
      t0 = a;
      s0 = scratch[k].second;
      t1 = b;
      s1 = scratch[k + 1].second;
      found = true;
    }
  }
  return found;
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
  const auto fine = static_cast<std::size_t>(fine_count(n));
  line_.reserve(static_cast<std::size_t>(n));
  flagged_.reserve(static_cast<std::size_t>(n));
  for (auto* v : {&state_, &fine_, &mid_}) v->reserve(fine);
  for (auto* v : {&state_flags_, &fine_flags_, &placed_}) v->reserve(fine);
  scratch_.reserve(fine);
  crossings_.reserve(256);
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
  // A first line that already follows a bent rod: the midpoints of the two
  // sides between the axis' ends (refine() then makes it local).
  line_.assign(static_cast<std::size_t>(n), Point::Zero());
  pair_sides(outline, outline.project(a), outline.project(b));
  state_flags_.assign(state_.size(), 0);
  output();
  return true;
}

bool CentreLine::find_end(const Polyline& outline, int end, double band_width, double& position, int& segment) {
  // The line's direction between 1.5 and 0.5 widths from this end (where
  // refine() put it on the outline's chords: not the last half width, which
  // only runs straight to the old end, or a bent end would bend it further),
  // continued to where it leaves the outline.
  scratch_.assign(state_, false);
  const double L = scratch_.length();
  const double near = std::clamp(0.5 * band_width, 1e-3, 0.25 * L), far = std::clamp(1.5 * band_width, 2e-3, 0.5 * L);
  const Point from = scratch_.at(end == 0 ? near : L - near);
  const Point back = scratch_.at(end == 0 ? far : L - far);
  Point tau = from - back;
  if (!(tau.norm() > 1e-12)) return false;
  tau.normalize();
  double t0 = 0, t1 = 0;
  int s0 = 0, s1 = 0;
  if (!outline.chord(from, tau, crossings_, t0, s0, t1, s1) || !(t1 > 0)) return false;
  position = outline.project(from + t1 * tau);
  segment = s1;
  return true;
}

void CentreLine::pair_sides(const Polyline& outline, double e0, double e1) {
  // Side A runs counter-clockwise from end 0 to end 1, side B clockwise;
  // the line is their midpoints at the same fraction of each.
  const double L = outline.length();
  const double a_len = std::fmod(e1 - e0 + 2 * L, L), b_len = L - a_len;
  const int fine = fine_count(static_cast<int>(line_.size()));
  mid_.resize(static_cast<std::size_t>(fine));
  for (int k = 0; k < fine; ++k) {
    const double f = static_cast<double>(k) / (fine - 1);
    mid_[static_cast<std::size_t>(k)] = 0.5 * (outline.at(e0 + f * a_len) + outline.at(e0 - f * b_len));
  }
  respace(mid_, state_);
}

void CentreLine::respace(const Points& from, Points& to) {
  scratch_.assign(from, false);
  const int fine = fine_count(static_cast<int>(line_.size()));
  to.resize(static_cast<std::size_t>(fine));
  for (int k = 0; k < fine; ++k) to[static_cast<std::size_t>(k)] = scratch_.at(scratch_.length() * k / (fine - 1));
}

void CentreLine::output() {
  scratch_.assign(state_, false);
  const int n = static_cast<int>(line_.size()), fine = static_cast<int>(state_.size());
  flagged_.assign(static_cast<std::size_t>(n), 0);
  for (int i = 0; i < n; ++i) {
    int seg = 0;
    line_[static_cast<std::size_t>(i)] = scratch_.at(scratch_.length() * i / (n - 1), &seg);
    flagged_[static_cast<std::size_t>(i)] = state_flags_[static_cast<std::size_t>(seg)] ||
                                            state_flags_[static_cast<std::size_t>(std::min(seg + 1, fine - 1))];
  }
  flagged_.front() = state_flags_.front();
  flagged_.back() = state_flags_.back();
}

double CentreLine::band_width(const Polyline& outline) {
  scratch_.assign(state_, false);
  return std::fabs(screen_area(outline.points())) / std::max(scratch_.length(), 1e-9);
}

double CentreLine::refine(const Polyline& outline, int iterations, double tolerance) {
  const int n = static_cast<int>(line_.size());
  double moved = 0.0;
  if (n < 2 || state_.size() < 2 || outline.length() <= 0) return moved;
  const int fine = static_cast<int>(state_.size());
  for (int it = 0; it < iterations; ++it) {
    const double width = band_width(outline);
    double e0 = 0, e1 = 0;
    int g0 = 0, g1 = 0;
    if (!find_end(outline, 0, width, e0, g0) || !find_end(outline, 1, width, e1, g1)) {
      state_flags_.assign(state_.size(), 1);
      output();
      return moved;
    }
    // The line through the new ends, sampled finely.
    const Point E0 = outline.at(e0), E1 = outline.at(e1);
    mid_.assign(state_.begin(), state_.end());
    mid_.front() = E0;
    mid_.back() = E1;
    respace(mid_, fine_);
    scratch_.assign(fine_, false);
    const double len = scratch_.length();
    fine_flags_.assign(static_cast<std::size_t>(fine), 0);
    placed_.assign(static_cast<std::size_t>(fine), 0);
    // More than half a width from both ends, each sample goes to the
    // midpoint of the outline's chord along the line's normal there; nearer
    // an end the chord would run into the end's cap, so those samples lie
    // on the straight line from the end to the first sample placed.
    mid_.assign(fine_.begin(), fine_.end());
    int first = -1, last = -1;
    const double spacing = len / (fine - 1);
    // The tangent over a width (half each side): smooth enough that
    // neighbouring normals do not cross inside the band.
    const int reach = std::max(2, static_cast<int>(std::ceil(0.5 * width / std::max(spacing, 1e-9))));
    for (int k = 1; k + 1 < fine; ++k) {
      const double s = spacing * k;
      if (s < 0.5 * width || len - s < 0.5 * width) continue;
      const int lo = std::max(0, k - reach), hi = std::min(fine - 1, k + reach);
      Point tau = fine_[static_cast<std::size_t>(hi)] - fine_[static_cast<std::size_t>(lo)];
      if (!(tau.norm() > 1e-12)) continue;
      tau.normalize();
      const Point nrm(-tau.y(), tau.x());
      double ta = 0, tb = 0;
      int sa = 0, sb = 0;
      const Point& p = fine_[static_cast<std::size_t>(k)];
      if (!outline.chord(p, nrm, crossings_, ta, sa, tb, sb)) continue;
      mid_[static_cast<std::size_t>(k)] = p + nrm * (0.5 * (ta + tb));
      fine_flags_[static_cast<std::size_t>(k)] = outline.segment_flagged(sa) || outline.segment_flagged(sb);
      placed_[static_cast<std::size_t>(k)] = 1;
      if (first < 0) first = k;
      last = k;
    }
    mid_.front() = E0;
    mid_.back() = E1;
    // An end is only as good as what placed it: its segment of the outline
    // and the chords within 1.5 widths that gave its direction.
    fine_flags_.front() = outline.segment_flagged(g0);
    fine_flags_.back() = outline.segment_flagged(g1);
    for (int k = 1; k + 1 < fine; ++k) {
      if (!fine_flags_[static_cast<std::size_t>(k)]) continue;
      if (spacing * k <= 1.5 * width) fine_flags_.front() = 1;
      if (len - spacing * k <= 1.5 * width) fine_flags_.back() = 1;
    }
    if (first > 0) {
      const Point A = mid_[static_cast<std::size_t>(first)], B = mid_[static_cast<std::size_t>(last)];
      for (int k = 1; k < first; ++k) {
        mid_[static_cast<std::size_t>(k)] = E0 + (A - E0) * (double(k) / first);
        fine_flags_[static_cast<std::size_t>(k)] = fine_flags_.front() || fine_flags_[static_cast<std::size_t>(first)];
      }
      for (int k = last + 1; k + 1 < fine; ++k) {
        mid_[static_cast<std::size_t>(k)] = B + (E1 - B) * (double(k - last) / (fine - 1 - last));
        fine_flags_[static_cast<std::size_t>(k)] = fine_flags_.back() || fine_flags_[static_cast<std::size_t>(last)];
      }
    }
    // Equally spaced again; the flags follow their samples' order.
    moved = 0.0;
    respace(mid_, fine_);
    for (int k = 0; k < fine; ++k)
      moved = std::max(moved, (fine_[static_cast<std::size_t>(k)] - state_[static_cast<std::size_t>(k)]).norm());
    state_.swap(fine_);
    state_flags_.assign(fine_flags_.begin(), fine_flags_.end());
    if (moved <= tolerance) break;
  }
  output();
  return moved;
}

}  // namespace softservo::outline
