#include "markers.hpp"

#include "initial_points.hpp"

#include "softservo/error.hpp"

#include <algorithm>
#include <cmath>

namespace softservo::trackers {

namespace {
// The cost of a point-dot pair outside the point's gate: finite, as the
// assignment needs, and far above any squared distance within an image.
constexpr double kForbidden = 1e12;
}  // namespace

const SettingsSpec<MarkerSettings>& MarkerSettings::spec() {
  using S = MarkerSettings;
  static const auto spec = [] {
    SettingsSpec<S> s;
    s.field("gate", &S::gate)
        .def(12.0)
        .above(0)
        .unit("px")
        .doc("a dot farther than this from a point's predicted position is not that point's");
    s.field("gate_growth", &S::gate_growth)
        .def(3.0)
        .at_least(0)
        .unit("px/frame")
        .doc("the gate widens by this for each frame a point is unseen (its prediction gets less certain)");
    s.field("max_gate", &S::max_gate).def(40.0).above(0).unit("px").doc("the gate never exceeds this");
    s.field("max_extrapolate", &S::max_extrapolate)
        .def(5)
        .range(0, 1000)
        .unit("frames")
        .doc("constant-velocity prediction of an unseen point runs for at most this many frames, then holds");
    s.field("search_margin", &S::search_margin)
        .def(10.0)
        .at_least(0)
        .unit("px")
        .doc(
            "dots are looked for only within gate + this of each prediction (the margin holds the whole dot: "
            "make it at least the dot diameter); the work per frame is bounded by k windows, not the image");
    s.field("max_blobs", &S::max_blobs)
        .def(256)
        .range(1, 100000)
        .doc("at most this many dots are considered per frame (bounds the per-frame work)");
    s.include(&S::points, InitialPointSettings::spec());
    s.include(&S::blobs, BlobSettings::spec());
    return s;
  }();
  return spec;
}

std::vector<ParamSpec> MarkerTracker::params() { return MarkerSettings::spec().params(); }

MarkerTracker::MarkerTracker(const Context& ctx)
    : settings_(ctx.params.as<MarkerSettings>()), who_(ctx.instance.empty() ? "markers" : ctx.instance) {
  const auto& c = settings_;
  expected_k_ = expected_point_count(c.points);
  gate_ = c.gate;
  gate_growth_ = c.gate_growth;
  max_gate_ = std::max(gate_, c.max_gate);
  max_extrapolate_ = c.max_extrapolate;
  max_blobs_ = c.max_blobs;
  search_margin_ = c.search_margin;
  detector_ = BlobDetector(c.blobs.options());
}

void MarkerTracker::init(const Frame* first, const TrackContext& ctx, PointSet& s) {
  if (!first || first->image.empty()) throw Error(who_ + ": markers needs a camera (no frame at init)");
  const cv::Mat& img = first->image;
  if (detector_.options().polarity == BlobOptions::Polarity::Color && img.channels() != 3)
    throw Error(who_ + ": polarity = color needs a colour camera, the first frame is grey");
  const auto pts = initial_points(settings_.points, settings_.blobs, img, detector_, who_);
  const int k = static_cast<int>(pts.size());
  detector_.reserve(img.cols, img.rows, max_blobs_);
  blobs_.reserve(max_blobs_);
  candidates_.reserve(max_blobs_);
  pred_.resize(k);
  gates_.resize(k);
  match_.resize(k);
  cost_.reserve(static_cast<std::size_t>(k) * (max_blobs_ + k));
  assignment_.reserve(k, max_blobs_ + k);
  tracks_.assign(k, Track{});
  for (int i = 0; i < k; ++i) tracks_[i].pos = pts[i];
  last_index_ = first->index - 1;
  initialised_ = true;
  // The first frame is tracked like any other: points from the config snap
  // to their dots (or stay invalid when none is within the gate), points
  // from detection match themselves.
  s.resize(k);
  track(first, ctx, s);
}

void MarkerTracker::track(const Frame* frame, const TrackContext&, PointSet& s) {
  if (!frame || frame->image.empty() || frame->index == last_index_) return;
  const std::int64_t index = frame->index;
  last_index_ = index;
  predict(index);
  detect_near_predictions(frame->image);
  select_candidates();
  assign();
  update_tracks(index);
  publish(s);
}

void MarkerTracker::predict(std::int64_t index) {
  const int k = point_count();
  for (int i = 0; i < k; ++i) {
    const Track& t = tracks_[i];
    const double dn = t.seen < 0 ? 0.0 : static_cast<double>(std::min<std::int64_t>(index - t.seen, max_extrapolate_));
    pred_[i] = t.pos + t.vel * dn;
    gates_[i] = std::min(gate_ + gate_growth_ * t.lost, max_gate_);
  }
}

void MarkerTracker::detect_near_predictions(const cv::Mat& image) {
  // Dots are searched for only around the predictions. Windows of nearby
  // points overlap and find the same dot twice: keep one copy.
  blobs_.clear();
  const int k = point_count();
  for (int i = 0; i < k; ++i) {
    const int h = static_cast<int>(std::ceil(gates_[i] + search_margin_));
    const std::size_t before = blobs_.size();
    detector_.detect(image, cv::Rect(cvFloor(pred_[i].x) - h, cvFloor(pred_[i].y) - h, 2 * h + 2, 2 * h + 2), blobs_,
                     true);
    std::size_t w = before;
    for (std::size_t j = before; j < blobs_.size(); ++j) {
      bool dup = false;
      for (std::size_t q = 0; q < before && !dup; ++q)
        dup = std::abs(blobs_[q].u - blobs_[j].u) < 0.5 && std::abs(blobs_[q].v - blobs_[j].v) < 0.5;
      if (!dup) blobs_[w++] = blobs_[j];
    }
    blobs_.resize(w);
  }
}

void MarkerTracker::select_candidates() {
  // Only dots inside some gate take part: keeps the assignment small.
  candidates_.clear();
  const int k = point_count();
  for (int j = 0; j < static_cast<int>(blobs_.size()); ++j)
    for (int i = 0; i < k; ++i) {
      const double du = blobs_[j].u - pred_[i].x, dv = blobs_[j].v - pred_[i].y;
      if (du * du + dv * dv <= gates_[i] * gates_[i]) {
        candidates_.push_back(j);
        break;
      }
    }
}

void MarkerTracker::assign() {
  // Columns: the candidates, then one "unseen" column per point. Leaving a
  // point unseen costs the same for every point and more than any match in
  // a gate, so the assignment first matches as many points as it can, then
  // minimises the total squared distance. (A cost that grew with a point's
  // gate would let a long-lost point with a wide gate take a dot from the
  // nearby point that owns it.) Out-of-gate pairs are forbidden by a large
  // finite cost.
  const int k = point_count();
  const int n = static_cast<int>(candidates_.size());
  const int m = n + k;
  const double unseen = max_gate_ * max_gate_ + 1.0;
  cost_.assign(static_cast<std::size_t>(k) * m, kForbidden);
  for (int i = 0; i < k; ++i) {
    const double g2 = gates_[i] * gates_[i];
    for (int c = 0; c < n; ++c) {
      const Blob& b = blobs_[candidates_[c]];
      const double du = b.u - pred_[i].x, dv = b.v - pred_[i].y;
      const double d2 = du * du + dv * dv;
      if (d2 <= g2) cost_[i * m + c] = d2;
    }
    cost_[i * m + n + i] = unseen;
  }
  assignment_.solve(cost_.data(), k, m, match_.data());
}

void MarkerTracker::update_tracks(std::int64_t index) {
  const int k = point_count();
  const int n = static_cast<int>(candidates_.size());
  const int m = n + k;
  for (int i = 0; i < k; ++i) {
    Track& t = tracks_[i];
    const int c = match_[i];
    if (c < n && cost_[i * m + c] < kForbidden) {
      const Blob& b = blobs_[candidates_[c]];
      const cv::Point2d q(b.u, b.v);
      if (t.seen >= 0 && t.lost == 0 && index > t.seen)
        t.vel = (q - t.pos) / static_cast<double>(index - t.seen);
      else
        t.vel = cv::Point2d(0, 0);  // first sighting or re-acquisition: no reliable velocity yet
      t.pos = q;
      t.seen = index;
      t.lost = 0;
      t.valid = true;
    } else {
      t.valid = false;
      ++t.lost;
    }
  }
}

void MarkerTracker::publish(PointSet& s) const {
  for (int i = 0; i < point_count(); ++i) {
    s.uv[2 * i] = tracks_[i].pos.x;
    s.uv[2 * i + 1] = tracks_[i].pos.y;
    s.valid[i] = tracks_[i].valid ? 1 : 0;
  }
}

}  // namespace softservo::trackers
