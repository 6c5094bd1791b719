// Conformance must fail this feature on `finite` only: the principal axis
// of n ≥ 3 points as (cos 2θ, sin 2θ) = (a, b)/‖(a, b)‖ with a = c_uu − c_vv,
// b = 2 c_uv. Coincident points are flagged; an isotropic set (a square:
// a = b = 0 with points spread out) is not, and gives 0/0 = NaN. Exists
// only from n = 3 on, so a kit that checks only the smallest n with random
// points never sees it.
#include <softservo/plugin.hpp>

#include <cmath>

namespace {

using namespace softservo;

class PrincipalAxisFeature final : public Feature {
 public:
  explicit PrincipalAxisFeature(const Context& ctx) : n_(ctx.feature_points) {
    if (n_ < 3) throw ConfigError("points", "needs at least 3 points");
  }
  int dimension() const override { return 2; }
  FeatureStatus eval(VectorCRef s, VectorRef eta, MatrixRef jac) const override {
    double mu = 0, mv = 0;
    for (int i = 0; i < n_; ++i) {
      mu += s(2 * i) / n_;
      mv += s(2 * i + 1) / n_;
    }
    double cuu = 0, cvv = 0, cuv = 0;
    for (int i = 0; i < n_; ++i) {
      const double du = s(2 * i) - mu, dv = s(2 * i + 1) - mv;
      cuu += du * du / n_;
      cvv += dv * dv / n_;
      cuv += du * dv / n_;
    }
    if (cuu + cvv < 1e-9) {  // coincident: no axis at all
      eta.setZero();
      jac.setZero();
      return FeatureStatus::Degenerate;
    }
    // The bug: no test for a = b = 0 (isotropic spread).
    const double a = cuu - cvv, b = 2 * cuv, r = std::sqrt(a * a + b * b), r3 = r * r * r;
    eta << a / r, b / r;
    for (int i = 0; i < n_; ++i) {
      const double du = s(2 * i) - mu, dv = s(2 * i + 1) - mv;
      const double da_du = 2 * du / n_, da_dv = -2 * dv / n_, db_du = 2 * dv / n_, db_dv = 2 * du / n_;
      jac(0, 2 * i) = (b * b * da_du - a * b * db_du) / r3;
      jac(0, 2 * i + 1) = (b * b * da_dv - a * b * db_dv) / r3;
      jac(1, 2 * i) = (a * a * db_du - a * b * da_du) / r3;
      jac(1, 2 * i + 1) = (a * a * db_dv - a * b * da_dv) / r3;
    }
    return FeatureStatus::Ok;
  }

 private:
  int n_;
};

}  // namespace

SOFTSERVO_PLUGIN(nan_isotropic_plugin,
                 softservo::describe<PrincipalAxisFeature>("broken_principal_axis", "1.0.0",
                                                           "principal axis of the points, NaN on isotropic sets", {}))
