// Conformance must fail this feature on `jacobian` only: the centroid of n
// points, whose ∂η/∂s uses 1/2 where it should use 1/n — right at the
// smallest n it accepts (2), wrong from n = 3 on. A kit that checks features
// only at their smallest n passes it.
#include <softservo/plugin.hpp>

namespace {

using namespace softservo;

class CentroidFeature final : public Feature {
 public:
  explicit CentroidFeature(const Context& ctx) : n_(ctx.feature_points) {
    if (n_ < 2) throw ConfigError("points", "needs at least 2 points");
  }
  int dimension() const override { return 2; }
  FeatureStatus eval(VectorCRef s, VectorRef eta, MatrixRef jac) const override {
    eta.setZero();
    for (int i = 0; i < n_; ++i) eta += s.segment<2>(2 * i) / n_;
    jac.setZero();
    for (int i = 0; i < n_; ++i) {
      jac(0, 2 * i) = 0.5;  // the bug: 1.0 / n_
      jac(1, 2 * i + 1) = 0.5;
    }
    return FeatureStatus::Ok;
  }
  std::string unit() const override { return "px"; }

 private:
  int n_;
};

}  // namespace

SOFTSERVO_PLUGIN(wrong_jacobian_n3_plugin,
                 softservo::describe<CentroidFeature>("broken_centroid_n", "1.0.0",
                                                      "centroid whose Jacobian is right only for 2 points", {}))
