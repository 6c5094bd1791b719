// Conformance must fail this feature on `no-alloc` only: the first point's
// coordinates, computed through a dynamic-size Eigen temporary — a heap
// allocation (malloc, not operator new) in every eval.
#include <softservo/plugin.hpp>

namespace {

using namespace softservo;

class AllocatingPointFeature final : public Feature {
 public:
  explicit AllocatingPointFeature(const Context& ctx) {
    if (ctx.feature_points < 1) throw ConfigError("points", "needs a point");
  }
  int dimension() const override { return 2; }
  FeatureStatus eval(VectorCRef s, VectorRef eta, MatrixRef jac) const override {
    const Vector twice = s.head(2) + s.head(2);  // the bug: a heap temporary in a [loop] call
    eta = 0.5 * twice;
    jac.setZero();
    jac(0, 0) = jac(1, 1) = 1.0;
    return FeatureStatus::Ok;
  }
  std::string unit() const override { return "px"; }
};

}  // namespace

SOFTSERVO_PLUGIN(allocating_feature_plugin,
                 softservo::describe<AllocatingPointFeature>("broken_allocating", "1.0.0",
                                                             "first point, through a heap temporary", {}))
