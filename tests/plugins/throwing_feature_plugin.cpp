// Conformance must report, not die of, plugin code that throws or aborts
// inside eval: both features below are a correct distance of two points
// except at coincident points, where `broken_throwing` throws and
// `broken_aborting` calls abort(). Every check that feeds coincident points
// fails naming the exception or the signal; the other checks still run and
// pass, and the run ends with its summary line.
#include <softservo/plugin.hpp>

#include <cstdlib>
#include <stdexcept>

namespace {

using namespace softservo;

template <bool Abort>
class FragileDistanceFeature final : public Feature {
 public:
  explicit FragileDistanceFeature(const Context& ctx) {
    if (ctx.feature_points != 2) throw ConfigError("points", "needs exactly 2 points");
  }
  int dimension() const override { return 1; }
  FeatureStatus eval(VectorCRef s, VectorRef eta, MatrixRef jac) const override {
    const Eigen::Vector2d d = s.segment<2>(2) - s.segment<2>(0);
    const double len = d.norm();
    if (len < 1e-9) {
      if (Abort) std::abort();
      throw std::runtime_error("coincident points");  // the bug: [loop] calls must not throw
    }
    eta(0) = len;
    const Eigen::Vector2d g = d / len;
    jac << -g.x(), -g.y(), g.x(), g.y();
    return FeatureStatus::Ok;
  }
  std::string unit() const override { return "px"; }
};

}  // namespace

SOFTSERVO_PLUGIN(throwing_feature_plugin,
                 softservo::describe<FragileDistanceFeature<false>>("broken_throwing", "1.0.0",
                                                                    "distance that throws on coincident points", {}),
                 softservo::describe<FragileDistanceFeature<true>>("broken_aborting", "1.0.0",
                                                                   "distance that aborts on coincident points", {}))
