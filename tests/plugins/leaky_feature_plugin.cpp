// Conformance must fail this feature on `leaks` only: every construction
// registers a buffer in a process-wide list that nothing ever empties, the
// way a plugin-level cache keyed by instance grows. The buffers stay
// reachable, so LeakSanitizer (sanitized builds) does not see a leak at exit:
// only the growth per construct+destroy shows it.
#include <softservo/plugin.hpp>

#include <memory>
#include <vector>

namespace {

using namespace softservo;

std::vector<std::unique_ptr<char[]>>& instance_buffers() {
  static std::vector<std::unique_ptr<char[]>> buffers;
  return buffers;
}

class LeakyPointFeature final : public Feature {
 public:
  explicit LeakyPointFeature(const Context& ctx) {
    if (ctx.feature_points < 1) throw ConfigError("points", "needs a point");
    instance_buffers().push_back(std::make_unique<char[]>(256));  // the bug: never released
  }
  int dimension() const override { return 2; }
  FeatureStatus eval(VectorCRef s, VectorRef eta, MatrixRef jac) const override {
    eta = s.head(2);
    jac.setZero();
    jac(0, 0) = jac(1, 1) = 1.0;
    return FeatureStatus::Ok;
  }
  std::string unit() const override { return "px"; }
};

}  // namespace

SOFTSERVO_PLUGIN(leaky_feature_plugin,
                 softservo::describe<LeakyPointFeature>("broken_leaky_feature", "1.0.0",
                                                        "first point; keeps a buffer per instance for good", {}))
