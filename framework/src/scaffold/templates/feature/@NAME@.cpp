// @NAME@ — a deformation feature: one block of η(s) and its analytic ∂η/∂s.
// As written: the centroid of the n selected points (2 values, px). Replace
// eval() with your feature; keep ∂η/∂s exact (conformance compares it with
// finite differences) and flag inputs where it is not defined.
#include <softservo/plugin.hpp>    // describe, SOFTSERVO_PLUGIN, the kind interfaces, ParamSpec, ConfigError
#include <softservo/settings.hpp>  // SettingsSpec, PerCoordinate: parameters declared once

namespace {

using namespace softservo;

// The parameters, declared once: each name is bound to the member it is
// read into, and the member's type fixes the parameter's type.
struct Settings {
  double scale = 1.0;

  static const SettingsSpec<Settings>& spec() {
    static const auto spec = [] {
      SettingsSpec<Settings> s;
      s.field("scale", &Settings::scale).def(1.0).above(0.0).doc("multiplies the centroid (example parameter)");
      return s;
    }();
    return spec;
  }
};

class @CLASS@ final : public Feature {
 public:
  explicit @CLASS@(const Context& ctx) : n_(ctx.feature_points), scale_(ctx.params.as<Settings>().scale) {
    if (n_ < 1) throw ConfigError("points", "@NAME@ needs at least 1 point");
  }
  static std::vector<ParamSpec> params() { return Settings::spec().params(); }

  int dimension() const override { return 2; }
  std::string unit() const override { return "px"; }

  // [loop] No allocation, no throw, never NaN.
  FeatureStatus eval(VectorCRef s, VectorRef eta, MatrixRef jac) const override {
    eta.setZero();
    jac.setZero();
    for (int i = 0; i < n_; ++i) {
      eta(0) += scale_ * s(2 * i) / n_;
      eta(1) += scale_ * s(2 * i + 1) / n_;
      jac(0, 2 * i) = scale_ / n_;
      jac(1, 2 * i + 1) = scale_ / n_;
    }
    return FeatureStatus::Ok;  // the centroid is defined for any points
  }

 private:
  int n_;
  double scale_;
};

}  // namespace

SOFTSERVO_PLUGIN(@NAME@, softservo::describe<@CLASS@>("@NAME@", "0.1.0", "centroid of the selected points (skeleton)",
                                                     @CLASS@::params()))
