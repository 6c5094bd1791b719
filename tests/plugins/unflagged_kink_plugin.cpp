// Conformance must fail this feature on `degenerate` only: the distance of
// two points, which at coincident points returns ∂η/∂s = 0 and status Ok.
// |p1 − p0| has a symmetric kink there: a central difference is 0 too and
// agrees, one-sided differences (±1) do not.
#include <softservo/plugin.hpp>

namespace {

using namespace softservo;

class KinkDistanceFeature final : public Feature {
 public:
  explicit KinkDistanceFeature(const Context& ctx) {
    if (ctx.feature_points != 2) throw ConfigError("points", "needs exactly 2 points");
  }
  int dimension() const override { return 1; }
  FeatureStatus eval(VectorCRef s, VectorRef eta, MatrixRef jac) const override {
    const Eigen::Vector2d d = s.segment<2>(2) - s.segment<2>(0);
    const double len = d.norm();
    eta(0) = len;
    if (len < 1e-9) {
      jac.setZero();
      return FeatureStatus::Ok;  // the bug: this is Degenerate
    }
    const Eigen::Vector2d g = d / len;
    jac << -g.x(), -g.y(), g.x(), g.y();
    return FeatureStatus::Ok;
  }
  std::string unit() const override { return "px"; }
};

}  // namespace

SOFTSERVO_PLUGIN(unflagged_kink_plugin,
                 softservo::describe<KinkDistanceFeature>("broken_kink", "1.0.0",
                                                          "distance of two points, coincidence not flagged", {}))
