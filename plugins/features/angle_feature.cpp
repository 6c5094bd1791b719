#include "features/angle_feature.hpp"

#include <softservo/settings.hpp>

#include "features/feature_checks.hpp"

#include <cmath>

namespace softservo::features {

namespace {
// Within this angle (rad) of 0 or π the arccos variant is at its kink.
constexpr double kKinkRad = 1e-9;
}  // namespace

namespace {

struct AngleSettings {
  std::string variant;
  Doubles reference;

  static const SettingsSpec<AngleSettings>& spec() {
    using S = AngleSettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.field("variant", &S::variant)
          .def("arccos")
          .one_of({"arccos", "atan2"})
          .doc(
              "arccos: θ = arccos(l·i) in [0, π] as eq. (24), kinked (Jacobian sign flip) where "
              "the line crosses i; atan2: signed θ in (-π, π], smooth through i, wraps only at ±π "
              "— choose it when the line may pass through the reference direction");
      s.field("reference", &S::reference)
          .def(Doubles{1.0, 0.0})
          .size(2)
          .doc("reference vector i (u, v) of eq. (24); normalised, must be non-zero");
      return s;
    }();
    return spec;
  }
};

}  // namespace

std::vector<ParamSpec> AngleFeature::params() { return AngleSettings::spec().params(); }

AngleFeature::AngleFeature(const Context& ctx) {
  const auto conf = ctx.params.as<AngleSettings>();
  require_points(ctx, 2, "angle");
  signed_ = conf.variant == "atan2";
  const Doubles ref = conf.reference;
  if (ref.size() != 2) throw ConfigError("reference", "reference must have 2 elements (u, v)");
  const double norm = std::hypot(ref[0], ref[1]);
  if (!(norm > 0.0) || !std::isfinite(norm))
    throw ConfigError("reference", "reference vector must be non-zero and finite");
  iu_ = ref[0] / norm;
  iv_ = ref[1] / norm;
}

FeatureStatus AngleFeature::eval(VectorCRef s, VectorRef eta, MatrixRef jac) const {
  jac.setZero();
  eta(0) = 0.0;
  if (!s.allFinite()) return FeatureStatus::Degenerate;
  const double du = s(0) - s(2), dv = s(1) - s(3);
  const double r2 = du * du + dv * dv;
  if (r2 < kCoincidentPx * kCoincidentPx) return FeatureStatus::Degenerate;

  const double a = iu_ * du + iv_ * dv;  // i·d
  const double c = iu_ * dv - iv_ * du;  // i × d
  const double phi = std::atan2(c, a);
  // ∂φ/∂d
  double gu = (-a * iv_ - c * iu_) / r2;
  double gv = (a * iu_ - c * iv_) / r2;

  FeatureStatus status = FeatureStatus::Ok;
  if (signed_) {
    eta(0) = phi;
  } else {
    eta(0) = std::fabs(phi);
    const double sine = std::fabs(c) / std::sqrt(r2);
    if (sine < kKinkRad) status = FeatureStatus::Degenerate;
    if (c < 0.0) {
      gu = -gu;
      gv = -gv;
    }
  }
  jac(0, 0) = gu;
  jac(0, 1) = gv;
  jac(0, 2) = -gu;
  jac(0, 3) = -gv;
  return status;
}

}  // namespace softservo::features
