#include "controllers/passivity_params.hpp"

namespace softservo::controllers {

namespace {

SettingsSpec<PassivitySettings> make_spec(bool with_iss_gain) {
  using S = PassivitySettings;
  SettingsSpec<S> s;
  s.field("damping", &S::damping)
      .def(Doubles{5.0})
      .above(0.0)
      .unit("1/s")
      .doc(
          "damping matrix C of eq. (11): one value (C = value·I) or the m diagonal entries; "
          "larger C = smoother, slower deformation (Remark 3; the paper uses 5)");
  if (with_iss_gain)
    s.field("iss_gain", &S::iss_gain)
        .def(0.01)
        .above(0.0)
        .unit("s")
        .doc(
            "ISS feedback gain c of eq. (17): the static term −c·∂U/∂η that makes the "
            "loop input-to-state stable under a disturbance d (Proposition 1; any c > 0, "
            "the paper uses 0.01)");
  s.field("slope", &S::slope)
      .def(3.0)
      .above(0.0)
      .unit("1/s²")
      .doc("slope of the saturated potential gradient ∂U/∂η = sat(slope·Δη) (eq. 29)");
  s.field("limit", &S::limit)
      .def(Doubles{20.0})
      .above(0.0)
      .unit("η unit/s²")
      .doc(
          "saturation r of eq. (29), one value or one per η coordinate (the paper: 20 px for "
          "points, 0.1 rad for angles, 0.1 for curvature)");
  s.include(&S::limits, LawLimits::spec());
  return s;
}

}  // namespace

const SettingsSpec<PassivitySettings>& PassivitySettings::spec(bool with_iss_gain) {
  static const auto plain = make_spec(false);
  static const auto robust = make_spec(true);
  return with_iss_gain ? robust : plain;
}

}  // namespace softservo::controllers
