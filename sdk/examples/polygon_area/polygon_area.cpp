#include "polygon_area.hpp"

#include <softservo/settings.hpp>

#include <cmath>

namespace polygon_area {

using namespace softservo;

namespace {

// The parameters, declared once: each name is bound to the member it is read into.
struct Settings {
  std::string orientation;
  double flat_ratio = 0;

  static const SettingsSpec<Settings>& spec() {
    static const auto spec = [] {
      SettingsSpec<Settings> s;
      s.field("orientation", &Settings::orientation)
          .def("screen_ccw")
          .one_of({"screen_ccw", "screen_cw"})
          .doc("vertex order whose area counts positive, as seen on screen (v down)");
      s.field("flat_ratio", &Settings::flat_ratio)
          .def(1e-6)
          .range(0.0, 0.01)
          .doc("|area| / perimeter² below this flags the polygon degenerate (collinear or coincident points)");
      return s;
    }();
    return spec;
  }
};

}  // namespace

std::vector<ParamSpec> PolygonArea::params() { return Settings::spec().params(); }

PolygonArea::PolygonArea(const Context& ctx) : n_(ctx.feature_points) {
  const auto settings = ctx.params.as<Settings>();
  sign_ = settings.orientation == "screen_ccw" ? -1.0 : 1.0;
  flat_ratio_ = settings.flat_ratio;
  if (n_ < 3) throw ConfigError("points", "polygon_area needs at least 3 points, got " + std::to_string(n_));
}

FeatureStatus PolygonArea::eval(VectorCRef s, VectorRef eta, MatrixRef jac) const {
  double twice_area = 0.0, perimeter = 0.0;
  for (int i = 0; i < n_; ++i) {
    const int next = (i + 1) % n_, prev = (i + n_ - 1) % n_;
    const double ui = s(2 * i), vi = s(2 * i + 1);
    twice_area += ui * s(2 * next + 1) - s(2 * next) * vi;
    perimeter += std::hypot(s(2 * next) - ui, s(2 * next + 1) - vi);
    jac(0, 2 * i) = sign_ * 0.5 * (s(2 * next + 1) - s(2 * prev + 1));
    jac(0, 2 * i + 1) = sign_ * 0.5 * (s(2 * prev) - s(2 * next));
  }
  eta(0) = sign_ * 0.5 * twice_area;
  const bool flat = std::abs(eta(0)) <= flat_ratio_ * perimeter * perimeter;
  return flat ? FeatureStatus::Degenerate : FeatureStatus::Ok;
}

}  // namespace polygon_area
