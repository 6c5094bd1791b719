// sim.outline: N points of the body's true outline, ordered as `contour` orders them.
#include "sim/outline_truth.hpp"

#include <softservo/error.hpp>
#include <softservo/settings.hpp>

#include <string>

namespace softservo::sim {

using softservo::ConfigError;
using softservo::ParamSpec;
using softservo::SettingsSpec;

namespace {

struct OutlineTruthSettings {
  int count;
  std::string outline;
  int start_marker;

  static const SettingsSpec<OutlineTruthSettings>& spec() {
    using S = OutlineTruthSettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.field("count", &S::count).def(std::int64_t{64}).range(3, 4096).doc("N: points on the outline");
      s.field("outline", &S::outline)
          .def("closed")
          .one_of({"closed", "open"})
          .doc("closed: the silhouette's outline; open: its centre line (a rod, a beam), end to end");
      s.field("start_marker", &S::start_marker)
          .def(std::int64_t{-1})
          .range(-1, 1 << 20)
          .doc(
              "closed: start at the outline point nearest this marker's projection (as contour's start = "
              "\"dot\"); open: begin at the end nearer to it. -1: the point right of the centroid (closed), the "
              "end of smaller u (open)");
      return s;
    }();
    return spec;
  }
};

}  // namespace

std::vector<ParamSpec> SimOutline::params() { return OutlineTruthSettings::spec().params(); }

SimOutline::SimOutline(const softservo::Context& ctx) : world_(world_of(ctx, "sim.outline")) {
  const auto conf = ctx.params.as<OutlineTruthSettings>();
  count_ = conf.count;
  open_ = conf.outline == "open";
  start_marker_ = conf.start_marker;
  if (start_marker_ >= world_.marker_count())
    throw ConfigError("start_marker", "sim.outline: start_marker = " + std::to_string(start_marker_) +
                                          ", but the world has " + std::to_string(world_.marker_count()) +
                                          " markers (object.markers)");
  marker_valid_.assign(static_cast<std::size_t>(world_.marker_count()), 0);
  marker_uv_.setZero(2 * world_.marker_count());
  points_.resize(static_cast<std::size_t>(count_));
  polygon_.reserve(4096);
  outline_.reserve(4096);
  line_.reserve(count_);
}

void SimOutline::init(const softservo::Frame* frame, const softservo::TrackContext& ctx, softservo::PointSet& s) {
  s.resize(count_);
  line_started_ = false;
  track(frame, ctx, s);
}

void SimOutline::track(const softservo::Frame*, const softservo::TrackContext&, softservo::PointSet& s) {
  if (s.size() != count_) s.resize(count_);  // init() was skipped
  if (!world_.true_outline(polygon_)) {
    std::fill(s.valid.begin(), s.valid.end(), std::uint8_t{0});
    return;
  }
  outline_.assign(polygon_, true);
  Eigen::Vector2d reference(-1e9, 0.0);  // open: the end of smaller u
  bool have_marker = false;
  if (start_marker_ >= 0) {
    world_.project_markers(marker_uv_, marker_valid_);
    reference = marker_uv_.segment<2>(2 * start_marker_);
    have_marker = true;
  }
  if (!open_) {
    const double start = have_marker ? outline_.project(reference) : outline_.default_start();
    outline_.resample(start, count_, points_.data());
  } else {
    if (!line_started_) {
      if (!have_marker) reference.y() = softservo::outline::area_centroid(polygon_).y();
      line_started_ = line_.initialise(outline_, count_, reference);
      if (line_started_) line_.refine(outline_, 300, 1e-6);
    } else {
      line_.refine(outline_, 100, 1e-6);
    }
    if (!line_started_) {
      std::fill(s.valid.begin(), s.valid.end(), std::uint8_t{0});
      return;
    }
    points_.assign(line_.points().begin(), line_.points().end());
  }
  const auto& cam = world_.camera();
  for (int i = 0; i < count_; ++i) {
    const Eigen::Vector2d& p = points_[static_cast<std::size_t>(i)];
    s.uv.segment<2>(2 * i) = p;
    s.valid[static_cast<std::size_t>(i)] = cam.inside_image(p) ? 1 : 0;
  }
}

}  // namespace softservo::sim
