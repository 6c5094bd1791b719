#include "features/curvature_feature.hpp"

#include <softservo/settings.hpp>

#include "features/feature_checks.hpp"

#include <cmath>

namespace softservo::features {

namespace {

struct CurvatureSettings {
  bool signed_result;
  double collinear_tolerance;

  static const SettingsSpec<CurvatureSettings>& spec() {
    using S = CurvatureSettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.field("signed", &S::signed_result)
          .def(false)
          .doc(
              "false: ξ = sin of the angle at s2 in [0, 1] as eqs. (26)-(27); true: signed "
              "ς/(‖s1−s2‖‖s2−s3‖) in [-1, 1], smooth through flatness and telling the bending side");
      s.field("collinear_tolerance", &S::collinear_tolerance)
          .def(1e-9)
          .range(0.0, 0.1)
          .doc(
              "|ξ| at or below this counts as collinear: ξ = 0 is returned and the result is flagged "
              "degenerate");
      return s;
    }();
    return spec;
  }
};

}  // namespace

std::vector<ParamSpec> CurvatureFeature::params() { return CurvatureSettings::spec().params(); }

CurvatureFeature::CurvatureFeature(const Context& ctx) {
  const auto conf = ctx.params.as<CurvatureSettings>();
  require_points(ctx, 3, "curvature");
  signed_ = conf.signed_result;
  collinear_tolerance_ = conf.collinear_tolerance;
}

FeatureStatus CurvatureFeature::eval(VectorCRef s, VectorRef eta, MatrixRef jac) const {
  jac.setZero();
  eta(0) = 0.0;
  if (!s.allFinite()) return FeatureStatus::Degenerate;
  const double u1 = s(0), v1 = s(1), u2 = s(2), v2 = s(3), u3 = s(4), v3 = s(5);
  const double a = std::hypot(u1 - u2, v1 - v2);
  const double c = std::hypot(u2 - u3, v2 - v3);
  if (a < kCoincidentPx || c < kCoincidentPx) return FeatureStatus::Degenerate;

  const double varsigma = u1 * (v2 - v3) + u2 * (v3 - v1) + u3 * (v1 - v2);
  const double xi_signed = varsigma / (a * c);
  // At or below: exact collinearity (ς = 0) is flagged even with tolerance
  // 0, where the unsigned ξ has its kink.
  const bool collinear = std::fabs(xi_signed) <= collinear_tolerance_;
  const double sigma = (signed_ || collinear || varsigma >= 0.0) ? 1.0 : -1.0;
  const double xi = sigma * xi_signed;  // the one-sided value when collinear

  // ∂ς/∂s
  const double dvs[6] = {v2 - v3, u3 - u2, v3 - v1, u1 - u3, v1 - v2, u2 - u1};
  // ∂a/∂s (s1, s2 only) and ∂c/∂s (s2, s3 only), divided by a and c
  const double au = (u1 - u2) / (a * a), av = (v1 - v2) / (a * a);
  const double cu = (u2 - u3) / (c * c), cv = (v2 - v3) / (c * c);
  const double dlog[6] = {au, av, -au + cu, -av + cv, -cu, -cv};
  for (int k = 0; k < 6; ++k) jac(0, k) = sigma * dvs[k] / (a * c) - xi * dlog[k];

  if (collinear) return FeatureStatus::Degenerate;  // ξ = 0 (eta already 0)
  eta(0) = xi;
  return FeatureStatus::Ok;
}

}  // namespace softservo::features
