#include "linear_tracker.hpp"

#include <softservo/settings.hpp>

#include <cmath>
#include <functional>

namespace softservo::testworld {

namespace {

struct LinearSettings {
  Rows initial_points;
  Rows B;
  double roll_deg;
  Doubles center;
  double noise_px;

  static const SettingsSpec<LinearSettings>& spec() {
    using S = LinearSettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.field("initial_points", &S::initial_points)
          .def(Rows{{300.0, 200.0}})
          .unit("px")
          .doc("rest positions s0 of the k points at x = 0, one [u, v] row per point");
      s.field("B", &S::B)
          .def(Rows{{2.0, 0.3}, {-0.4, 1.5}})
          .unit("px per x unit")
          .doc("∂s/∂x of the unrolled camera: 2k rows (u0, v0, u1, ...) × m columns");
      s.field("roll_deg", &S::roll_deg)
          .def(0.0)
          .range(-180.0, 180.0)
          .unit("deg")
          .doc("camera roll about the optical axis; rotates the whole image about `center`");
      s.field("center", &S::center)
          .def(Doubles{320.0, 240.0})
          .size(2)
          .unit("px")
          .doc("principal point the roll turns about");
      s.field("noise_px", &S::noise_px)
          .def(0.0)
          .at_least(0.0)
          .unit("px")
          .doc("standard deviation of Gaussian noise added to every coordinate");
      s.alias("points", "initial_points");  // its old name; `points` means point indices everywhere else
      return s;
    }();
    return spec;
  }
};

}  // namespace

std::vector<ParamSpec> LinearTracker::params() { return LinearSettings::spec().params(); }

LinearTracker::LinearTracker(const Context& ctx) : rng_(ctx.seed ^ std::hash<std::string>{}(ctx.instance)) {
  const auto c = ctx.params.as<LinearSettings>();
  noise_ = c.noise_px;
  const Rows& pts = c.initial_points;
  const Rows& B = c.B;
  if (pts.empty() || pts.front().size() != 2) throw ConfigError("initial_points", "needs rows of 2 values [u, v]");
  const int k = static_cast<int>(pts.size());
  if (static_cast<int>(B.size()) != 2 * k)
    throw ConfigError("B", "needs 2k = " + std::to_string(2 * k) + " rows (one per point coordinate), got " +
                               std::to_string(B.size()));
  const int m = static_cast<int>(B.front().size());
  s0_.resize(2 * k);
  for (int j = 0; j < k; ++j) s0_.segment<2>(2 * j) << pts[j][0], pts[j][1];
  Matrix Bm(2 * k, m);
  for (int r = 0; r < 2 * k; ++r)
    for (int col = 0; col < m; ++col) Bm(r, col) = B[r][col];
  center_ << c.center[0], c.center[1];
  const double a = c.roll_deg * M_PI / 180.0;
  R_ << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  B_ = Bm;
  for (int j = 0; j < k; ++j) B_.middleRows<2>(2 * j) = R_ * Bm.middleRows<2>(2 * j);
}

void LinearTracker::project(VectorCRef x, PointSet& s) {
  const int k = point_count();
  for (int j = 0; j < k; ++j) {
    Eigen::Vector2d p = center_ + R_ * (s0_.segment<2>(2 * j) - center_) + B_.middleRows<2>(2 * j) * x;
    if (noise_ > 0) p += noise_ * Eigen::Vector2d(gauss_(rng_), gauss_(rng_));
    s.uv.segment<2>(2 * j) = p;
    s.valid[static_cast<std::size_t>(j)] = 1;
  }
}

void LinearTracker::init(const Frame*, const TrackContext& ctx, PointSet& s) {
  if (ctx.x.size() != B_.cols())
    throw Error("linear tracker: B has " + std::to_string(B_.cols()) + " columns but the robots give " +
                std::to_string(ctx.x.size()) + " coordinates");
  s.resize(point_count());
  project(ctx.x, s);
}

void LinearTracker::track(const Frame*, const TrackContext& ctx, PointSet& s) { project(ctx.x, s); }

}  // namespace softservo::testworld
