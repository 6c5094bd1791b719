#include "lucas_kanade.hpp"

#include "initial_points.hpp"
#include "settings_groups.hpp"

#include "softservo/error.hpp"

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include <algorithm>
#include <cmath>

namespace softservo::trackers {

namespace {

// The pyramidal Lucas–Kanade step and the checks of its answer.
void declare_optical_flow(SettingsSpec<LucasKanadeSettings>& s) {
  using S = LucasKanadeSettings;
  s.field("window", &S::window)
      .def(21)
      .range(3, 101)
      .unit("px")
      .doc("side of the LK search window at each pyramid level (odd)");
  s.field("levels", &S::levels).def(3).range(0, 8).doc("pyramid levels above the full image (0 = no pyramid)");
  s.field("max_iterations", &S::max_iterations).def(30).range(1, 1000).doc("LK iterations per level at most");
  s.field("epsilon", &S::epsilon)
      .def(0.01)
      .above(0)
      .unit("px")
      .doc("LK stops iterating when the update is smaller than this");
  s.field("min_eigenvalue", &S::min_eigenvalue)
      .def(1e-4)
      .at_least(0)
      .doc(
          "a point whose window's spatial-gradient matrix has a smaller minimum eigenvalue (normalised by "
          "the window area, as OpenCV does) is untrackable: invalid");
  s.field("max_error", &S::max_error)
      .def(30.0)
      .at_least(0)
      .unit("grey level")
      .doc("largest mean absolute difference between the windows in consecutive frames; 0 disables");
  s.field("fb_threshold", &S::fb_threshold)
      .def(0.5)
      .at_least(0)
      .unit("px")
      .doc(
          "forward-backward check: tracked back to the previous frame, a point must land within this of "
          "where it started; 0 disables (and halves the LK cost)");
}

// The sub-pixel refinement of LK's answer.
void declare_refinement(SettingsSpec<LucasKanadeSettings>& s) {
  using S = LucasKanadeSettings;
  s.field("refine", &S::refine)
      .def("centroid")
      .one_of({"none", "corner", "centroid"})
      .doc(
          "sub-pixel refinement of the LK result: corner = cv::cornerSubPix (for corner-like features: "
          "on round dots it is unstable), centroid = the weighted centroid of the dot under the point "
          "(for marker dots; a point with no dot under it keeps LK's answer); both remove the slow drift "
          "of frame-to-frame LK");
  s.field("refine_every_frame", &S::refine_every_frame)
      .def(true)
      .doc("refine every tracked point each frame; false = the initial points only");
  s.field("subpix_window", &S::subpix_window)
      .def(8)
      .range(1, 50)
      .unit("px")
      .doc(
          "half-side of the refinement window (cornerSubPix's window, or the area searched for the dot); "
          "make it at least the dot radius + 2");
}

// The appearance check: each point's patch against its reference, and the image border.
void declare_appearance(SettingsSpec<LucasKanadeSettings>& s) {
  using S = LucasKanadeSettings;
  s.field("template_size", &S::template_size)
      .def(15)
      .range(5, 101)
      .unit("px")
      .doc("side of the patch kept at init for the appearance check");
  s.field("min_similarity", &S::min_similarity)
      .def(0.8)
      .range(-1, 1)
      .doc(
          "normalised cross-correlation of a point's patch with its reference patch below which the point is "
          "invalid (occluded, lost); -1 disables");
  s.field("template_update", &S::template_update)
      .def(0.2)
      .range(0, 1)
      .doc(
          "each frame a point passes, its reference patch moves this fraction towards the current patch, so "
          "slow changes of appearance (foreshortening, shading) pass and abrupt ones (occlusion) do not; "
          "0 = keep the init patch");
  s.field("border", &S::border)
      .def(8)
      .range(0, 1000)
      .unit("px")
      .doc(
          "a point closer than this to the image edge is invalid (never clamped); at least template_size/2 "
          "is checked");
}

// Finding a lost point again, the initial points and the dot detector.
void declare_recovery(SettingsSpec<LucasKanadeSettings>& s) {
  using S = LucasKanadeSettings;
  s.field("reseed", &S::reseed)
      .def(true)
      .doc("look for a lost point's dot near its last good position each frame and resume from it");
  s.field("reseed_radius", &S::reseed_radius)
      .def(25.0)
      .above(0)
      .unit("px")
      .doc("how far from its last good position a lost point's dot may be found");
  s.include(&S::points, InitialPointSettings::spec());
  s.include(&S::blobs, BlobSettings::spec());
}

}  // namespace

const SettingsSpec<LucasKanadeSettings>& LucasKanadeSettings::spec() {
  static const auto spec = spec_of_groups<LucasKanadeSettings>(
      {declare_optical_flow, declare_refinement, declare_appearance, declare_recovery});
  return spec;
}

std::vector<ParamSpec> LucasKanadeTracker::params() { return LucasKanadeSettings::spec().params(); }

LucasKanadeTracker::LucasKanadeTracker(const Context& ctx)
    : settings_(ctx.params.as<LucasKanadeSettings>()), who_(ctx.instance.empty() ? "lucas_kanade" : ctx.instance) {
  const auto& c = settings_;
  expected_k_ = expected_point_count(c.points);
  if (c.window % 2 == 0) throw ConfigError("window", "window must be odd, got " + std::to_string(c.window));
  win_ = cv::Size(c.window, c.window);
  levels_ = c.levels;
  criteria_ = cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, c.max_iterations, c.epsilon);
  min_eig_ = c.min_eigenvalue;
  max_error_ = c.max_error;
  fb_threshold_ = c.fb_threshold;
  refine_ = c.refine == "none" ? Refine::None : c.refine == "corner" ? Refine::Corner : Refine::Centroid;
  refine_every_frame_ = c.refine_every_frame;
  subpix_half_ = c.subpix_window;
  template_size_ = c.template_size | 1;
  min_similarity_ = c.min_similarity;
  template_update_ = c.template_update;
  border_ = std::max(c.border, template_size_ / 2 + 1);
  reseed_ = c.reseed;
  reseed_radius_ = c.reseed_radius;
  BlobOptions bo = c.blobs.options();
  bo.border = border_;
  detector_ = BlobDetector(bo);
}

const cv::Mat& LucasKanadeTracker::grey_of(const Frame& f) {
  if (f.image.channels() == 1) return f.image;
  cv::cvtColor(f.image, grey_, cv::COLOR_BGR2GRAY);
  return grey_;
}

bool LucasKanadeTracker::inside(const cv::Point2f& p) const {
  return std::isfinite(p.x) && std::isfinite(p.y) && p.x >= border_ && p.y >= border_ && p.x <= width_ - 1 - border_ &&
         p.y <= height_ - 1 - border_;
}

// Zero-mean normalised cross-correlation with the init patch, written out so
// that it does not allocate (cv::matchTemplate does).
double LucasKanadeTracker::similarity(const cv::Mat& grey, const cv::Point2f& p, int i) {
  if (min_similarity_ <= -1.0) return 1.0;
  cv::getRectSubPix(grey, cv::Size(template_size_, template_size_), p, patch_, CV_32F);
  const double mean = cv::mean(patch_)[0];
  double num = 0, den = 0;
  const cv::Mat& t = templates_[i];
  for (int y = 0; y < template_size_; ++y) {
    const float* a = t.ptr<float>(y);
    const float* b = patch_.ptr<float>(y);
    for (int x = 0; x < template_size_; ++x) {
      const double d = b[x] - mean;
      num += a[x] * d;
      den += d * d;
    }
  }
  if (den <= 1e-9 || template_norm_[i] <= 1e-9) return 0.0;
  return num / std::sqrt(den * template_norm_[i]);
}

// Moves point i's reference patch towards patch_, the patch similarity()
// just extracted at its accepted position.
void LucasKanadeTracker::update_template(int i) {
  if (template_update_ <= 0 || min_similarity_ <= -1.0) return;
  const double mean = cv::mean(patch_)[0];
  cv::Mat& t = templates_[i];
  double norm = 0;
  for (int y = 0; y < template_size_; ++y) {
    float* a = t.ptr<float>(y);
    const float* b = patch_.ptr<float>(y);
    for (int x = 0; x < template_size_; ++x) {
      a[x] = static_cast<float>((1 - template_update_) * a[x] + template_update_ * (b[x] - mean));
      norm += static_cast<double>(a[x]) * a[x];
    }
  }
  template_norm_[i] = norm;
}

void LucasKanadeTracker::refine_points(const cv::Mat& grey, std::vector<cv::Point2f>& pts) {
  found_.assign(pts.size(), 0);
  if (pts.empty() || refine_ == Refine::None) return;
  if (refine_ == Refine::Centroid) {
    // The nearest dot whose centroid lies within half the window; none:
    // the point is texture, not a dot, and keeps LK's answer.
    const int h = subpix_half_;
    for (std::size_t j = 0; j < pts.size(); ++j) {
      cv::Point2f& p = pts[j];
      detector_.detect(grey, cv::Rect(cvRound(p.x) - h, cvRound(p.y) - h, 2 * h + 1, 2 * h + 1), blobs_);
      double best = 0.5 * h;
      const cv::Point2f lk = p;
      for (const Blob& b : blobs_) {
        const double d = std::hypot(b.u - lk.x, b.v - lk.y);
        if (d <= best) best = d, p = cv::Point2f(static_cast<float>(b.u), static_cast<float>(b.v)), found_[j] = 1;
      }
    }
    return;
  }
  // Refinement must not carry a point away: a move of more than half the
  // window means cornerSubPix found another structure; keep LK's answer then.
  back_.assign(pts.begin(), pts.end());
  cv::cornerSubPix(grey, pts, cv::Size(subpix_half_, subpix_half_), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 0.005));
  for (std::size_t j = 0; j < pts.size(); ++j) {
    const cv::Point2f d = pts[j] - back_[j];
    if (!std::isfinite(pts[j].x) || !std::isfinite(pts[j].y) || d.dot(d) > 0.25f * subpix_half_ * subpix_half_)
      pts[j] = back_[j];
  }
}

void LucasKanadeTracker::init(const Frame* first, const TrackContext&, PointSet& s) {
  if (!first || first->image.empty()) throw Error(who_ + ": lucas_kanade needs a camera (no frame at init)");
  const cv::Mat& grey = grey_of(*first);
  width_ = grey.cols;
  height_ = grey.rows;
  const auto init_pts = initial_points(settings_.points, settings_.blobs, first->image, detector_, who_);
  const int k = static_cast<int>(init_pts.size());
  pts_.resize(k);
  for (int i = 0; i < k; ++i)
    pts_[i] = cv::Point2f(static_cast<float>(init_pts[i].x), static_cast<float>(init_pts[i].y));
  detector_.reserve(width_, height_, 64);
  blobs_.reserve(64);
  {
    std::vector<cv::Point2f> in;
    for (const auto& p : pts_)
      if (inside(p)) in.push_back(p);
    refine_points(grey, in);
    is_dot_.assign(k, 0);
    for (std::size_t i = 0, j = 0; i < pts_.size(); ++i)
      if (inside(pts_[i])) is_dot_[i] = found_[j], pts_[i] = in[j++];
  }
  valid_.assign(k, 0);
  templates_.assign(k, cv::Mat());
  template_norm_.assign(k, 0.0);
  for (int i = 0; i < k; ++i) {
    valid_[i] = inside(pts_[i]) ? 1 : 0;
    cv::Mat t;
    cv::getRectSubPix(grey, cv::Size(template_size_, template_size_), pts_[i], t, CV_32F);
    t -= cv::mean(t)[0];
    templates_[i] = t;
    template_norm_[i] = t.dot(t);
  }
  // Scratch sized for k points so track() only reuses it.
  active_.reserve(k);
  from_.reserve(k), to_.reserve(k), back_.reserve(k);
  status_.reserve(k), back_status_.reserve(k), err_.reserve(k), back_err_.reserve(k), found_.reserve(k);
  patch_.create(template_size_, template_size_, CV_32F);
  cv::buildOpticalFlowPyramid(grey, prev_pyr_, win_, levels_, true);
  next_pyr_ = prev_pyr_;
  for (auto& m : next_pyr_) m = m.clone();
  last_index_ = first->index;
  initialised_ = true;
  s.resize(k);
  publish(s);
}

bool LucasKanadeTracker::reseed(const cv::Mat& grey, int i) {
  const cv::Point2f c = pts_[i];
  const int r = static_cast<int>(std::ceil(reseed_radius_)) + subpix_half_;
  detector_.detect(grey, cv::Rect(static_cast<int>(c.x) - r, static_cast<int>(c.y) - r, 2 * r + 1, 2 * r + 1), blobs_);
  // Nearest candidates first; a dot already followed by another point is not
  // this point's dot.
  std::sort(blobs_.begin(), blobs_.end(), [&](const Blob& a, const Blob& b) {
    return std::hypot(a.u - c.x, a.v - c.y) < std::hypot(b.u - c.x, b.v - c.y);
  });
  for (const Blob& b : blobs_) {
    const cv::Point2f q(static_cast<float>(b.u), static_cast<float>(b.v));
    if (std::hypot(q.x - c.x, q.y - c.y) > reseed_radius_ || !inside(q)) continue;
    bool taken = false;
    for (int j = 0; j < point_count(); ++j)
      if (j != i && valid_[j] && std::hypot(pts_[j].x - q.x, pts_[j].y - q.y) < template_size_ / 2.0) taken = true;
    if (taken || similarity(grey, q, i) < min_similarity_) continue;
    pts_[i] = q;
    update_template(i);
    return true;
  }
  return false;
}

void LucasKanadeTracker::track(const Frame* frame, const TrackContext&, PointSet& s) {
  // The camera holds its last frame when it is slower than the loop: there
  // is nothing new to track then, and s keeps its values.
  if (!frame || frame->image.empty() || frame->index == last_index_) return;
  if (frame->image.cols != width_ || frame->image.rows != height_) {
    std::fill(valid_.begin(), valid_.end(), 0);  // a resized stream is not the scene we followed
    publish(s);
    return;
  }
  last_index_ = frame->index;
  const cv::Mat& grey = grey_of(*frame);
  cv::buildOpticalFlowPyramid(grey, next_pyr_, win_, levels_, true);

  active_.clear();
  from_.clear();
  for (int i = 0; i < point_count(); ++i)
    if (valid_[i]) active_.push_back(i), from_.push_back(pts_[i]);

  if (!active_.empty()) {
    cv::calcOpticalFlowPyrLK(prev_pyr_, next_pyr_, from_, to_, status_, err_, win_, levels_, criteria_, 0, min_eig_);
    if (fb_threshold_ > 0)
      cv::calcOpticalFlowPyrLK(next_pyr_, prev_pyr_, to_, back_, back_status_, back_err_, win_, levels_, criteria_, 0,
                               min_eig_);
    for (std::size_t j = 0; j < active_.size(); ++j) {
      bool ok = status_[j] && (max_error_ <= 0 || err_[j] <= max_error_) && inside(to_[j]);
      if (ok && fb_threshold_ > 0) {
        const cv::Point2f d = back_[j] - from_[j];
        ok = back_status_[j] && std::sqrt(d.dot(d)) <= fb_threshold_;
      }
      if (!ok) valid_[active_[j]] = 0;
    }
    // Keep the survivors in to_ (compacted), refine them, check appearance.
    std::size_t n = 0;
    for (std::size_t j = 0; j < active_.size(); ++j)
      if (valid_[active_[j]]) active_[n] = active_[j], to_[n] = to_[j], ++n;
    active_.resize(n);
    to_.resize(n);
    if (refine_every_frame_) refine_points(grey, to_);
    for (std::size_t j = 0; j < n; ++j) {
      const int i = active_[j];
      // A point that started on a dot is its dot: no dot under it (hidden,
      // or LK slid off) means it is lost, whatever LK says.
      const bool dot_ok = !(refine_every_frame_ && refine_ == Refine::Centroid && is_dot_[i] && !found_[j]);
      if (dot_ok && inside(to_[j]) && similarity(grey, to_[j], i) >= min_similarity_) {
        pts_[i] = to_[j];
        update_template(i);
      } else {
        valid_[i] = 0;
      }
    }
  }
  if (reseed_)
    for (int i = 0; i < point_count(); ++i)
      if (!valid_[i] && reseed(grey, i)) valid_[i] = 1;

  std::swap(prev_pyr_, next_pyr_);
  publish(s);
}

void LucasKanadeTracker::publish(PointSet& s) const {
  for (int i = 0; i < point_count(); ++i) {
    s.uv[2 * i] = pts_[i].x;
    s.uv[2 * i + 1] = pts_[i].y;
    s.valid[i] = valid_[i];
  }
}

}  // namespace softservo::trackers
