#include "features/moments_feature.hpp"

#include <softservo/error.hpp>
#include <softservo/settings.hpp>

#include "features/feature_checks.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace softservo::features {

namespace {

struct MomentsSettings {
  Strings components;
  double axis_deg;
  double min_area;
  double min_anisotropy;

  static const SettingsSpec<MomentsSettings>& spec() {
    using S = MomentsSettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.field("components", &S::components)
          .def(Strings{"area", "centroid", "orientation"})
          .one_of({"area", "centroid", "orientation"})
          .doc(
              "which moments η holds, always in the order area (1 value, px^2), centroid (2, px), "
              "orientation (1, rad)");
      s.field("axis_deg", &S::axis_deg)
          .def(0.0)
          .range(-180, 180)
          .unit("deg")
          .doc(
              "θ0: the orientation is returned in (θ0 − 90°, θ0 + 90°], from +u towards +v; put θ0 near the "
              "object's expected axis (θ wraps half a turn away from it)");
      s.field("min_area", &S::min_area)
          .def(1e-6)
          .at_least(0)
          .unit("px^2")
          .doc(
              "|area| at or below this is degenerate (collinear or collapsed outline): the centroid falls back "
              "to the mean of the points, θ to θ0");
      s.field("min_anisotropy", &S::min_anisotropy)
          .def(1e-6)
          .range(0, 0.1)
          .doc(
              "an outline whose second moments differ by at most this fraction of their sum has no major "
              "axis (a circle, a regular polygon): θ = θ0, flagged degenerate");
      return s;
    }();
    return spec;
  }
};

// The six edge sums of Green's theorem, and their derivatives with respect
// to one vertex (x, y), shifted coordinates.
struct Sums {
  double A = 0, u = 0, v = 0, uu = 0, vv = 0, uv = 0;
};

// Adds to (dx, dy) the derivatives of edge (a → b)'s terms with respect to
// vertex a (first = true) or b.
void add_edge_derivative(double xa, double ya, double xb, double yb, bool first, Sums& dx, Sums& dy) {
  const double w = xb * ya - xa * yb;
  // ∂w and the ∂p of each term p·w with respect to the vertex.
  double wx, wy, pu_x, pv_y, puu_x, pvv_y, puv_x, puv_y;
  if (first) {
    wx = -yb;
    wy = xb;
    puu_x = 2 * xa + xb;
    pvv_y = 2 * ya + yb;
    puv_x = yb + 2 * ya;
    puv_y = 2 * xa + xb;
  } else {
    wx = ya;
    wy = -xa;
    puu_x = xa + 2 * xb;
    pvv_y = ya + 2 * yb;
    puv_x = 2 * yb + ya;
    puv_y = xa + 2 * xb;
  }
  pu_x = 1.0;
  pv_y = 1.0;
  const double pu = xa + xb, pv = ya + yb;
  const double puu = xa * xa + xa * xb + xb * xb, pvv = ya * ya + ya * yb + yb * yb;
  const double puv = xa * yb + 2 * xa * ya + 2 * xb * yb + xb * ya;
  dx.A += wx;
  dy.A += wy;
  dx.u += pu_x * w + pu * wx;
  dy.u += pu * wy;
  dx.v += pv * wx;
  dy.v += pv_y * w + pv * wy;
  dx.uu += puu_x * w + puu * wx;
  dy.uu += puu * wy;
  dx.vv += pvv * wx;
  dy.vv += pvv_y * w + pvv * wy;
  dx.uv += puv_x * w + puv * wx;
  dy.uv += puv_y * w + puv * wy;
}

double wrap_pi(double a) {
  // into (−π, π]
  a = std::remainder(a, 2.0 * M_PI);
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

}  // namespace

std::vector<ParamSpec> MomentsFeature::params() { return MomentsSettings::spec().params(); }

MomentsFeature::MomentsFeature(const Context& ctx) {
  const auto conf = ctx.params.as<MomentsSettings>();
  require_at_least_points(ctx, 3, "moments");
  n_ = ctx.feature_points;
  const auto has = [&](const char* c) { return std::count(conf.components.begin(), conf.components.end(), c); };
  if (conf.components.empty())
    throw ConfigError("components",
                      "moments: components is empty; give some of \"area\", \"centroid\", "
                      "\"orientation\"");
  for (const char* c : {"area", "centroid", "orientation"})
    if (has(c) > 1) throw ConfigError("components", std::string("moments: components names \"") + c + "\" twice");
  int row = 0;
  if (has("area")) row_area_ = row++;
  if (has("centroid")) {
    row_centroid_ = row;
    row += 2;
  }
  if (has("orientation")) row_orientation_ = row++;
  dim_ = row;
  axis_ = conf.axis_deg * M_PI / 180.0;
  min_area_ = conf.min_area;
  min_anisotropy_ = conf.min_anisotropy;
}

std::string MomentsFeature::unit() const {
  std::string u;
  if (row_area_ >= 0) u += "px^2";
  if (row_centroid_ >= 0) u += std::string(u.empty() ? "" : ", ") + "px";
  if (row_orientation_ >= 0) u += std::string(u.empty() ? "" : ", ") + "rad";
  return u;
}

FeatureStatus MomentsFeature::eval(VectorCRef s, VectorRef eta, MatrixRef jac) const {
  jac.setZero();
  eta.setZero();
  if (row_orientation_ >= 0) eta(row_orientation_) = axis_;
  if (!s.allFinite()) return FeatureStatus::Degenerate;
  const int N = n_;
  // Shifted to the first point: the formulas give the same moments about
  // any origin, so the shift is a constant of this evaluation (not
  // differentiated), and large pixel coordinates do not cancel.
  const double u0 = s(0), v0 = s(1);
  const auto X = [&](int j) { return s(2 * j) - u0; };
  const auto Y = [&](int j) { return s(2 * j + 1) - v0; };
  Sums S;
  for (int a = 0; a < N; ++a) {
    const int b = a + 1 == N ? 0 : a + 1;
    const double xa = X(a), ya = Y(a), xb = X(b), yb = Y(b);
    const double w = xb * ya - xa * yb;
    S.A += w;
    S.u += (xa + xb) * w;
    S.v += (ya + yb) * w;
    S.uu += (xa * xa + xa * xb + xb * xb) * w;
    S.vv += (ya * ya + ya * yb + yb * yb) * w;
    S.uv += (xa * yb + 2 * xa * ya + 2 * xb * yb + xb * ya) * w;
  }
  const double area = 0.5 * S.A;
  if (row_area_ >= 0) eta(row_area_) = area;
  bool degenerate = false;

  if (!(std::fabs(area) > min_area_)) {
    // No area to divide by: the area's own derivative still holds (½ ∂S_A),
    // the centroid is the mean point, θ = θ0.
    if (row_area_ >= 0)
      for (int i = 0; i < N; ++i) {
        const int p = i == 0 ? N - 1 : i - 1, q = i + 1 == N ? 0 : i + 1;
        jac(row_area_, 2 * i) = 0.5 * (Y(p) - Y(q));
        jac(row_area_, 2 * i + 1) = 0.5 * (X(q) - X(p));
      }
    if (row_centroid_ >= 0) {
      double mu = 0, mv = 0;
      for (int i = 0; i < N; ++i) {
        mu += s(2 * i);
        mv += s(2 * i + 1);
        jac(row_centroid_, 2 * i) = 1.0 / N;
        jac(row_centroid_ + 1, 2 * i + 1) = 1.0 / N;
      }
      eta(row_centroid_) = mu / N;
      eta(row_centroid_ + 1) = mv / N;
    }
    return FeatureStatus::Degenerate;
  }

  const double cu = S.u / (3 * S.A), cv = S.v / (3 * S.A);
  const double muu = S.uu / (6 * S.A), mvv = S.vv / (6 * S.A), muv = S.uv / (12 * S.A);
  const double Muu = muu - cu * cu, Mvv = mvv - cv * cv, Muv = muv - cu * cv;
  const double ca = Muu - Mvv, cb = 2 * Muv;
  const double spread = std::hypot(ca, cb);
  const bool isotropic = !(spread > min_anisotropy_ * std::fabs(Muu + Mvv)) || spread == 0.0;
  if (row_centroid_ >= 0) {
    eta(row_centroid_) = cu + u0;
    eta(row_centroid_ + 1) = cv + v0;
  }
  if (row_orientation_ >= 0) {
    if (isotropic)
      degenerate = true;
    else
      eta(row_orientation_) = axis_ + 0.5 * wrap_pi(std::atan2(cb, ca) - 2 * axis_);
  }

  for (int i = 0; i < N; ++i) {
    const int p = i == 0 ? N - 1 : i - 1, q = i + 1 == N ? 0 : i + 1;
    Sums dx, dy;
    add_edge_derivative(X(p), Y(p), X(i), Y(i), false, dx, dy);  // edge p → i
    add_edge_derivative(X(i), Y(i), X(q), Y(q), true, dx, dy);   // edge i → q
    for (int c = 0; c < 2; ++c) {
      const Sums& d = c == 0 ? dx : dy;
      const int col = 2 * i + c;
      if (row_area_ >= 0) jac(row_area_, col) = 0.5 * d.A;
      const double rel = d.A / S.A;
      const double dcu = d.u / (3 * S.A) - cu * rel, dcv = d.v / (3 * S.A) - cv * rel;
      if (row_centroid_ >= 0) {
        jac(row_centroid_, col) = dcu;
        jac(row_centroid_ + 1, col) = dcv;
      }
      if (row_orientation_ >= 0 && !isotropic) {
        const double dMuu = d.uu / (6 * S.A) - muu * rel - 2 * cu * dcu;
        const double dMvv = d.vv / (6 * S.A) - mvv * rel - 2 * cv * dcv;
        const double dMuv = d.uv / (12 * S.A) - muv * rel - cu * dcv - cv * dcu;
        const double da = dMuu - dMvv, db = 2 * dMuv;
        jac(row_orientation_, col) = 0.5 * (ca * db - cb * da) / (spread * spread);
      }
    }
  }
  return degenerate ? FeatureStatus::Degenerate : FeatureStatus::Ok;
}

}  // namespace softservo::features
