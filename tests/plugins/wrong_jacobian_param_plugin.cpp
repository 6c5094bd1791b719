// Conformance must fail this feature on `jacobian` only: η = u1 − u0 or
// u1 + u0 (parameter `mode`), whose ∂η/∂s is the difference's in both modes
// — right for the default, wrong for the other choice. A kit that checks
// only the default parameters passes it.
#include <softservo/plugin.hpp>

namespace {

using namespace softservo;

struct ModeSettings {
  std::string mode;
  static const SettingsSpec<ModeSettings>& spec() {
    static const auto spec = [] {
      SettingsSpec<ModeSettings> s;
      s.field("mode", &ModeSettings::mode)
          .def("difference")
          .one_of({"difference", "sum"})
          .doc("difference: η = u1 − u0; sum: η = u1 + u0");
      return s;
    }();
    return spec;
  }
};

class ModeFeature final : public Feature {
 public:
  explicit ModeFeature(const Context& ctx) : sum_(ctx.params.as<ModeSettings>().mode == "sum") {
    if (ctx.feature_points != 2) throw ConfigError("points", "needs exactly 2 points");
  }
  int dimension() const override { return 1; }
  FeatureStatus eval(VectorCRef s, VectorRef eta, MatrixRef jac) const override {
    eta(0) = sum_ ? s(2) + s(0) : s(2) - s(0);
    jac << -1.0, 0.0, 1.0, 0.0;  // the bug: the sum's is (1, 0, 1, 0)
    return FeatureStatus::Ok;
  }
  std::string unit() const override { return "px"; }

 private:
  bool sum_;
};

}  // namespace

SOFTSERVO_PLUGIN(wrong_jacobian_param_plugin,
                 softservo::describe<ModeFeature>("broken_mode", "1.0.0",
                                                  "difference or sum of two u coordinates, Jacobian wrong for sum",
                                                  ModeSettings::spec()))
