#include "contour.hpp"

#include "iso_contour.hpp"
#include "settings_groups.hpp"

#include "softservo/error.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace softservo::trackers {

using outline::Point;

namespace {

// What is traced: how many points, a closed outline or a centre line, in which channel.
void declare_outline(SettingsSpec<ContourSettings>& s) {
  using S = ContourSettings;
  s.field("count", &S::count).def(std::int64_t{64}).range(3, 4096).doc("N: points on the outline (or centre line)");
  s.field("outline", &S::outline)
      .def("closed")
      .one_of({"closed", "open"})
      .doc(
          "closed: the object's outline, counter-clockwise on screen, equally spaced by arc length; open: its "
          "centre line (a rod, a beam), end to end");
  s.field("channel", &S::channel)
      .def("grey")
      .one_of({"grey", "red", "green", "blue", "yellow_blue", "red_green"})
      .doc(
          "the image channel segmented: grey, one colour, or an opponent colour (yellow_blue = 128 + (R+G)/2 - "
          "B: a yellow object on a blue cloth with grey grippers between; red_green = 128 + (R-G)/2)");
}

// How the object is told from the backdrop: the mask, cleaned and of a least size.
void declare_segmentation(SettingsSpec<ContourSettings>& s) {
  using S = ContourSettings;
  s.field("segment", &S::segment)
      .def("otsu")
      .one_of({"otsu", "threshold"})
      .doc(
          "otsu: the threshold is Otsu's split of the first frame's histogram, kept for the run; threshold: "
          "`threshold` (give it when occluders are in view: Otsu's two classes would put them with the object)");
  s.field("threshold", &S::threshold)
      .def(std::int64_t{128})
      .range(0, 255)
      .doc("the object's threshold in the channel with segment = \"threshold\"");
  s.field("polarity", &S::polarity)
      .def("bright")
      .one_of({"bright", "dark"})
      .doc("bright: the object is above the threshold (a light object on a dark backdrop); dark: below it");
  s.field("backdrop_level", &S::backdrop_level)
      .optional()
      .range(0, 255)
      .doc("the backdrop's level in the channel; absent: the median of the first frame's non-object pixels");
  s.field("backdrop_tolerance", &S::backdrop_tolerance)
      .def(25.0)
      .range(0, 255)
      .doc(
          "a pixel within this of the backdrop level is backdrop; one neither object nor backdrop is an "
          "occluder (a gripper, an arm)");
  s.field("open_px", &S::open_px)
      .def(std::int64_t{3})
      .range(0, 31)
      .unit("px")
      .doc("square opening of the mask (removes specks smaller than this; 0 or 1: none)");
  s.field("close_px", &S::close_px)
      .def(std::int64_t{5})
      .range(0, 31)
      .unit("px")
      .doc("square closing of the mask (fills pores and dots narrower than this at the edge; 0 or 1: none)");
  s.field("min_area", &S::min_area)
      .def(std::int64_t{200})
      .range(1, 100000000)
      .unit("px")
      .doc("the object must cover at least this many pixels; a frame without one leaves every point invalid");
}

// The outline on the mask, and which of its points are valid (occluders, the image edge).
void declare_edges(SettingsSpec<ContourSettings>& s) {
  using S = ContourSettings;
  s.field("smooth", &S::smooth)
      .def(1.0)
      .range(0, 10)
      .unit("px")
      .doc(
          "σ of the Gaussian on the object's mask whose 0.5 iso-line is the outline (averages the pixel "
          "staircase; rounds corners by about σ)");
  s.field("probe", &S::probe)
      .def(3.0)
      .range(0.5, 50)
      .unit("px")
      .doc(
          "each outline point looks this far outwards: backdrop (or the object) there means the object's own "
          "edge, anything else an occluder");
  s.field("occlusion", &S::occlusion)
      .def("invalid")
      .one_of({"invalid", "bridge"})
      .doc(
          "invalid: points on an occluded stretch are invalid; bridge: the stretch is replaced by the straight "
          "chord between its visible ends and its points are valid (for grippers rigidly holding the object)");
  s.field("border", &S::border)
      .def(std::int64_t{3})
      .range(0, 1000)
      .unit("px")
      .doc("points within this of the image edge are invalid (the object is cut by the image there)");
}

// Where the points start along the outline, frame after frame; the centre line's refinement.
void declare_ordering(SettingsSpec<ContourSettings>& s) {
  using S = ContourSettings;
  s.field("start", &S::start)
      .def("alignment")
      .one_of({"alignment", "dot"})
      .doc(
          "closed outlines: alignment: the start moves with the outline (best match to the last frame's "
          "points); dot: the outline point nearest a dark dot painted on the object (no drift)");
  s.field("anchor", &S::anchor)
      .optional()
      .size(2)
      .unit("px")
      .doc(
          "[u, v] in the first frame: closed: the start is the outline point nearest it (start = \"dot\": the "
          "dot nearest it); open: the first end is the one nearer to it. Absent: the point right of the "
          "centroid (closed), the end of smaller u (open)");
  s.field("dot_threshold", &S::dot_threshold)
      .def(std::int64_t{70})
      .range(1, 255)
      .doc("start = \"dot\": a dot pixel is darker than this (grey level)");
  s.field("dot_gate", &S::dot_gate)
      .def(15.0)
      .above(0)
      .unit("px")
      .doc("start = \"dot\": the dot is looked for within this of where it was (4x this at the first frame)");
  s.field("iterations", &S::iterations)
      .def(std::int64_t{5})
      .range(1, 1000)
      .doc("open outlines: rounds of centre-line refinement per frame (from the last frame's line)");
}

}  // namespace

const SettingsSpec<ContourSettings>& ContourSettings::spec() {
  static const auto spec =
      spec_of_groups<ContourSettings>({declare_outline, declare_segmentation, declare_edges, declare_ordering});
  return spec;
}

std::vector<ParamSpec> ContourTracker::params() { return ContourSettings::spec().params(); }

ContourTracker::ContourTracker(const Context& ctx)
    : settings_(ctx.params.as<ContourSettings>()), who_(ctx.instance.empty() ? "contour" : ctx.instance) {
  const auto& c = settings_;
  n_ = c.count;
  open_ = c.outline == "open";
  bridge_ = c.occlusion == "bridge";
  dot_start_ = c.start == "dot";
  if (open_ && dot_start_)
    throw ConfigError("start", who_ + ": start = \"dot\" is for closed outlines; an open one starts at an end");
  SegmentationOptions o;
  o.channel = SegmentationOptions::parse_channel(c.channel);
  o.otsu = c.segment == "otsu";
  o.threshold = c.threshold;
  o.bright = c.polarity == "bright";
  o.open_px = c.open_px;
  o.close_px = c.close_px;
  o.backdrop_level = c.backdrop_level.value_or(-1);
  o.backdrop_tolerance = c.backdrop_tolerance;
  seg_ = Segmentation(o);
  BlobOptions dots;
  dots.polarity = BlobOptions::Polarity::Dark;
  dots.threshold = c.dot_threshold;
  dots.min_area = 3;
  dots.max_area = 2000;
  dots_ = BlobDetector(dots);
}

void ContourTracker::init(const Frame* first, const TrackContext&, PointSet& s) {
  if (!first || first->image.empty()) throw Error(who_ + ": contour needs a camera (no frame at init)");
  const cv::Mat& img = first->image;
  width_ = img.cols;
  height_ = img.rows;
  seg_.init(img);
  component_ = cv::Mat::zeros(height_, width_, CV_8U);
  field_ = cv::Mat::zeros(height_, width_, CV_32F);
  blurred_ = cv::Mat::zeros(height_, width_, CV_32F);
  // An outline longer than 8 image perimeters is noise, not an object.
  max_vertices_ = static_cast<std::size_t>(16) * (width_ + height_);
  for (auto* v : {&traced_, &bridged_}) v->reserve(max_vertices_);
  flags_.reserve(max_vertices_);
  bridged_flags_.reserve(max_vertices_);
  chord_.reserve(max_vertices_);
  outline_.reserve(max_vertices_);
  line_.reserve(n_);
  points_.assign(static_cast<std::size_t>(n_), Point::Zero());
  previous_.assign(static_cast<std::size_t>(n_), Point::Zero());
  segments_.assign(static_cast<std::size_t>(n_), 0);
  valid_.assign(static_cast<std::size_t>(n_), 0);
  previous_valid_.assign(static_cast<std::size_t>(n_), 0);
  dots_.reserve(width_, height_, 64);
  blobs_.reserve(64);
  last_roi_ = cv::Rect();
  have_points_ = false;
  if (!find_outline(img))
    throw Error(who_ + ": no object in the first frame (nothing of at least min_area = " +
                std::to_string(settings_.min_area) + " px " + (seg_.options().bright ? "above" : "below") +
                " the threshold " + std::to_string(seg_.threshold()) + " in channel " + settings_.channel +
                "; the backdrop's level is " + std::to_string(seg_.backdrop_level()) + ")");
  sample(img, true);
  last_index_ = first->index;
  initialised_ = true;
  s.resize(n_);
  publish(s);
}

void ContourTracker::track(const Frame* frame, const TrackContext&, PointSet& s) {
  if (!frame || frame->image.empty() || frame->index == last_index_ || !initialised_) return;
  last_index_ = frame->index;
  if (find_outline(frame->image))
    sample(frame->image, false);
  else
    std::fill(valid_.begin(), valid_.end(), std::uint8_t{0});
  publish(s);
}

bool ContourTracker::find_outline(const cv::Mat& image) {
  seg_.segment(image);
  // OpenCV's contour search allocates; everything it allocates is freed here.
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(seg_.mask(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  const int best = pick_object(contours);
  if (best < 0) return false;
  if (!trace_object(contours, best)) return false;
  flag_vertices();
  centroid_ = outline::area_centroid(traced_);
  if (bridge_) {
    bridge_occlusions();
  } else {
    chord_.assign(traced_.size(), 0);
    outline_.assign(traced_, true, &flags_);
  }
  perimeter_ = outline_.length();
  return outline_.length() > 0;
}

// The object: the external contour holding the last outline's centroid
// (while big enough), else the largest; -1 when none is big enough.
int ContourTracker::pick_object(const std::vector<std::vector<cv::Point>>& contours) const {
  int best = -1, holding = -1;
  double best_size = 0;
  const cv::Point2f last(static_cast<float>(centroid_.x()), static_cast<float>(centroid_.y()));
  for (int i = 0; i < static_cast<int>(contours.size()); ++i) {
    const auto& c = contours[static_cast<std::size_t>(i)];
    // About the pixel count: the area between the boundary pixels' centres
    // plus half the boundary (Pick's theorem).
    const double size = cv::contourArea(c) + 0.5 * cv::arcLength(c, true) + 1.0;
    if (size < settings_.min_area) continue;
    if (size > best_size) {
      best_size = size;
      best = i;
    }
    if (have_points_ && holding < 0 && cv::pointPolygonTest(c, last, false) >= 0) holding = i;
  }
  return holding >= 0 ? holding : best;
}

// The object alone, filled, blurred, in a window around it; its outer
// iso-line at 0.5 into traced_, counter-clockwise.
bool ContourTracker::trace_object(const std::vector<std::vector<cv::Point>>& contours, int best) {
  const double sigma = settings_.smooth;
  const int margin = static_cast<int>(std::ceil(3 * sigma)) + 2;
  const cv::Rect box = cv::boundingRect(contours[static_cast<std::size_t>(best)]);
  const cv::Rect roi = cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) &
                       cv::Rect(0, 0, width_, height_);
  if (!last_roi_.empty()) component_(last_roi_).setTo(0);
  last_roi_ = roi;
  cv::Mat comp = component_(roi);
  cv::drawContours(comp, contours, best, cv::Scalar(1), cv::FILLED, cv::LINE_8, cv::noArray(), 0, -roi.tl());
  seg_.open(comp);
  cv::Mat field = field_(roi), blurred = blurred_(roi);
  comp.convertTo(field, CV_32F);
  if (sigma > 0)
    cv::GaussianBlur(field, blurred, cv::Size(0, 0), sigma, sigma, cv::BORDER_CONSTANT | cv::BORDER_ISOLATED);
  else
    field.copyTo(blurred);
  const int seed_row = box.y + box.height / 2 - roi.y;
  if (!trace_outer_iso_line(blurred, 0.5f, seed_row, Point(roi.x, roi.y), max_vertices_, traced_)) return false;
  outline::make_counter_clockwise(traced_);
  return true;
}

// Occlusion and the image's edge, vertex by vertex, into flags_.
void ContourTracker::flag_vertices() {
  const std::size_t M = traced_.size();
  flags_.assign(M, 0);
  const double b = settings_.border;
  for (std::size_t i = 0; i < M; ++i) {
    const Point& p = traced_[i];
    if (p.x() < b || p.y() < b || p.x() > width_ - 1 - b || p.y() > height_ - 1 - b) {
      flags_[i] = kCut;
      continue;
    }
    const Point t = traced_[i + 1 == M ? 0 : i + 1] - traced_[i == 0 ? M - 1 : i - 1];
    const double len = t.norm();
    if (!(len > 0)) continue;
    const Point q = p + settings_.probe * Point(-t.y(), t.x()) / len;  // outwards (counter-clockwise on screen)
    const int x = static_cast<int>(std::lround(q.x())), y = static_cast<int>(std::lround(q.y()));
    if (x < 0 || y < 0 || x >= width_ || y >= height_)
      flags_[i] = kCut;
    else if (!seg_.is_backdrop(x, y) && !seg_.is_object(x, y))
      flags_[i] = kOccluded;
  }
  // The blur still feels an occluder probe + 2σ px along the outline from
  // where it touches: spread the flag that far both ways.
  const double reach = settings_.probe + 2 * settings_.smooth;
  bridged_flags_.assign(flags_.begin(), flags_.end());  // (scratch: the flags before spreading)
  for (std::size_t i = 0; i < M; ++i) {
    if (!(bridged_flags_[i] & kOccluded)) continue;
    for (int dir = -1; dir <= 1; dir += 2) {
      double walked = 0;
      std::size_t j = i;
      for (std::size_t k = 0; k < M; ++k) {
        const std::size_t next = dir > 0 ? (j + 1 == M ? 0 : j + 1) : (j == 0 ? M - 1 : j - 1);
        walked += (traced_[next] - traced_[j]).norm();
        if (walked > reach) break;
        flags_[next] |= kOccluded;
        j = next;
      }
    }
  }
}

void ContourTracker::bridge_occlusions() {
  // Each run of occluded vertices is left out: the segment from the last
  // visible vertex before it to the first after it is its chord.
  const std::size_t M = traced_.size();
  std::size_t first = M;
  for (std::size_t i = 0; i < M && first == M; ++i)
    if (!(flags_[i] & kOccluded)) first = i;
  bridged_.clear();
  bridged_flags_.clear();
  chord_.clear();
  if (first < M)
    for (std::size_t k = 0; k < M; ++k) {
      const std::size_t i = (first + k) % M;
      if (flags_[i] & kOccluded) {
        chord_.back() = 1;
        continue;
      }
      bridged_.push_back(traced_[i]);
      bridged_flags_.push_back(flags_[i] & kCut);
      chord_.push_back(0);
    }
  if (bridged_.size() < 3) {  // (nearly) everything occluded: nothing to bridge between
    chord_.assign(M, 0);
    outline_.assign(traced_, true, &flags_);
    return;
  }
  outline_.assign(bridged_, true, &bridged_flags_);
}

double ContourTracker::alignment_start(const outline::Polyline& p) const {
  // The arc shift that brings the N new points closest to the last frame's
  // (valid ones), searched ±1.5 spacings around the last start's projection.
  const double step = p.length() / n_;
  const double predicted = p.project(previous_.front());
  constexpr int kSamples = 15;  // each side
  double cost[2 * kSamples + 1];
  int best = 0;
  for (int k = -kSamples; k <= kSamples; ++k) {
    const double start = predicted + k * (1.5 * step / kSamples);
    double e = 0;
    for (int i = 0; i < n_; ++i)
      if (previous_valid_[static_cast<std::size_t>(i)])
        e += (p.at(start + i * step) - previous_[static_cast<std::size_t>(i)]).squaredNorm();
    cost[k + kSamples] = e;
    if (e < cost[best]) best = k + kSamples;
  }
  double offset = best - kSamples;
  if (best > 0 && best < 2 * kSamples) {  // the parabola through the minimum and its neighbours
    const double a = cost[best - 1], c = cost[best], d = cost[best + 1];
    const double denom = a - 2 * c + d;
    if (denom > 0) offset += 0.5 * (a - d) / denom;
  }
  return predicted + offset * (1.5 * step / kSamples);
}

bool ContourTracker::find_dot(const cv::Mat& image, const Point& near, double gate, Point& dot) {
  // Within the gate of `near`, or anywhere on the object for an infinite gate.
  cv::Rect window = last_roi_;
  if (std::isfinite(gate)) {
    const int h = static_cast<int>(std::ceil(gate)) + 6;
    window = cv::Rect(static_cast<int>(std::floor(near.x())) - h, static_cast<int>(std::floor(near.y())) - h, 2 * h + 2,
                      2 * h + 2);
  }
  dots_.detect(image, window, blobs_);
  double best = gate;
  bool found = false;
  for (const Blob& b : blobs_) {
    const int x = static_cast<int>(std::lround(b.u)), y = static_cast<int>(std::lround(b.v));
    if (x < 0 || y < 0 || x >= width_ || y >= height_ || !component_.ptr<std::uint8_t>(y)[x])
      continue;  // not on the object
    const double d = std::hypot(b.u - near.x(), b.v - near.y());
    if (d <= best) {
      best = d;
      dot = Point(b.u, b.v);
      found = true;
    }
  }
  return found;
}

void ContourTracker::sample(const cv::Mat& image, bool first) {
  const auto& c = settings_;
  const Point anchor = c.anchor ? Point((*c.anchor)[0], (*c.anchor)[1]) : Point::Zero();
  std::fill(valid_.begin(), valid_.end(), std::uint8_t{1});
  occluded_ = 0;
  if (!open_) {
    double start = 0;
    if (first) {
      start = c.anchor ? outline_.project(anchor) : outline_.default_start();
      if (dot_start_) {
        // The dot nearest the anchor (within 4 gates), or the one nearest
        // the default start anywhere on the object.
        const Point near = c.anchor ? anchor : outline_.at(start);
        const double gate = c.anchor ? 4 * c.dot_gate : std::numeric_limits<double>::infinity();
        if (!find_dot(image, near, gate, dot_))
          throw Error(who_ + ": start = \"dot\": no dark dot (below " + std::to_string(c.dot_threshold) +
                      ") on the object" +
                      (c.anchor ? " within " + std::to_string(static_cast<int>(4 * c.dot_gate)) + " px of the anchor"
                                : std::string()));
        dot_seen_ = true;
        start = outline_.project(dot_);
      }
    } else {
      Point dot;
      dot_seen_ = dot_start_ && find_dot(image, dot_, c.dot_gate, dot);
      if (dot_seen_) {
        dot_ = dot;
        start = outline_.project(dot_);
      } else {
        start = alignment_start(outline_);
      }
    }
    outline_.resample(start, n_, points_.data(), segments_.data());
    for (int i = 0; i < n_; ++i) {
      const int seg = segments_[static_cast<std::size_t>(i)];
      const bool flagged = outline_.segment_flagged(seg);
      const int next = seg + 1 == outline_.size() ? 0 : seg + 1;
      const bool on_occluder =
          bridge_ ? chord_[static_cast<std::size_t>(seg)] != 0
                  : ((flags_[static_cast<std::size_t>(seg)] | flags_[static_cast<std::size_t>(next)]) & kOccluded) != 0;
      valid_[static_cast<std::size_t>(i)] = flagged ? 0 : 1;
      occluded_ += on_occluder ? 1 : 0;
    }
  } else {
    bool ok = true;
    if (first) {
      const Point hint = c.anchor ? anchor : Point(-1e9, centroid_.y());
      ok = line_.initialise(outline_, n_, hint);
      if (!ok) throw Error(who_ + ": no centre line: the object's outline has no major axis in the first frame");
      line_.refine(outline_, 100, 1e-3);
    } else {
      line_.refine(outline_, c.iterations, 1e-3);
    }
    points_.assign(line_.points().begin(), line_.points().end());
    for (int i = 0; i < n_; ++i) {
      const bool flagged = line_.touched_flagged()[static_cast<std::size_t>(i)] != 0;
      valid_[static_cast<std::size_t>(i)] = flagged ? 0 : 1;
      occluded_ += flagged ? 1 : 0;
    }
  }
  const double b = c.border;
  for (int i = 0; i < n_; ++i) {
    const Point& p = points_[static_cast<std::size_t>(i)];
    if (!(p.x() >= b && p.y() >= b && p.x() <= width_ - 1 - b && p.y() <= height_ - 1 - b))
      valid_[static_cast<std::size_t>(i)] = 0;
  }
  // The reference of the next frame's alignment: where the points were,
  // and which of them were the object's own (a frame without the object
  // keeps the last one that had it).
  previous_.assign(points_.begin(), points_.end());
  previous_valid_.assign(valid_.begin(), valid_.end());
  have_points_ = true;
}

void ContourTracker::publish(PointSet& s) const {
  if (s.size() != n_) s.resize(n_);
  for (int i = 0; i < n_; ++i) {
    s.uv[2 * i] = points_[static_cast<std::size_t>(i)].x();
    s.uv[2 * i + 1] = points_[static_cast<std::size_t>(i)].y();
    s.valid[static_cast<std::size_t>(i)] = valid_[static_cast<std::size_t>(i)];
  }
}

}  // namespace softservo::trackers
