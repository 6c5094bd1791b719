// Conformance must fail this feature on `angles` only: the direction of the
// line through two points, in degrees, declared an angle of period 2π (the
// host would wrap its error by 2π, 360 times too fine). Its ∂η/∂s is the
// exact derivative of what it returns, so every other check passes.
#include <softservo/angles.hpp>
#include <softservo/plugin.hpp>

#include <cmath>

namespace {

using namespace softservo;

constexpr double kDegrees = 180.0 / M_PI;

class DegreeAngleFeature final : public Feature, public AngleCoordinates {
 public:
  explicit DegreeAngleFeature(const Context& ctx) {
    if (ctx.feature_points != 2) throw ConfigError("points", "needs exactly 2 points");
  }
  int dimension() const override { return 1; }
  FeatureStatus eval(VectorCRef s, VectorRef eta, MatrixRef jac) const override {
    jac.setZero();
    eta(0) = 0.0;
    const double du = s(2) - s(0), dv = s(3) - s(1), r2 = du * du + dv * dv;
    if (!(r2 > 1e-12)) return FeatureStatus::Degenerate;
    eta(0) = kDegrees * std::atan2(dv, du);
    const double gu = -dv / r2 * kDegrees, gv = du / r2 * kDegrees;
    jac << -gu, -gv, gu, gv;
    return FeatureStatus::Ok;
  }
  std::string unit() const override { return "deg"; }
  double period(int) const noexcept override { return 2.0 * M_PI; }  // the bug: 360 for degrees
};

}  // namespace

SOFTSERVO_PLUGIN(degree_angle_plugin,
                 softservo::describe<DegreeAngleFeature>("broken_degree_angle", "1.0.0",
                                                         "a line's direction in degrees, declared period 2π", {}))
