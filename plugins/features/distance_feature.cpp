#include "features/distance_feature.hpp"

#include <softservo/settings.hpp>

#include "features/feature_checks.hpp"

#include <cmath>

namespace softservo::features {

namespace {

struct DistanceSettings {
  std::string mode;
  std::string axis;
  Doubles bias;

  static const SettingsSpec<DistanceSettings>& spec() {
    using S = DistanceSettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.field("mode", &S::mode)
          .def("centroid")
          .one_of({"centroid", "norm"})
          .doc(
              "centroid: a coordinate of the centroid (midpoint for 2 points) of the points; "
              "norm: distance of the centroid from the bias vector e (eq. 22)");
      s.field("axis", &S::axis)
          .def("u")
          .one_of({"u", "v", "both"})
          .doc(
              "centroid mode: which image coordinate(s) of the centroid form the block "
              "(both = a 2-coordinate block [c_u, c_v]); ignored in norm mode");
      s.field("bias", &S::bias)
          .def(Doubles{0.0, 0.0})
          .size(2)
          .unit("px")
          .doc("norm mode: the bias vector e of eq. (22), image coordinates (u, v)");
      return s;
    }();
    return spec;
  }
};

}  // namespace

std::vector<ParamSpec> DistanceFeature::params() { return DistanceSettings::spec().params(); }

DistanceFeature::DistanceFeature(const Context& ctx) {
  const auto conf = ctx.params.as<DistanceSettings>();
  require_at_least_points(ctx, 1, "distance");
  n_ = ctx.feature_points;
  mode_ = conf.mode == "norm" ? Mode::Norm : Mode::Centroid;
  const auto& axis = conf.axis;
  axis_ = axis == "u" ? 0 : axis == "v" ? 1 : 2;
  dim_ = (mode_ == Mode::Centroid && axis_ == 2) ? 2 : 1;
  const Doubles bias = conf.bias;
  if (bias.size() != 2) throw ConfigError("bias", "bias must have 2 elements (u, v)");
  bias_u_ = bias[0];
  bias_v_ = bias[1];
}

FeatureStatus DistanceFeature::eval(VectorCRef s, VectorRef eta, MatrixRef jac) const {
  jac.setZero();
  if (!s.allFinite()) {
    eta.setZero();
    return FeatureStatus::Degenerate;
  }
  double cu = 0.0, cv = 0.0;
  for (int j = 0; j < n_; ++j) {
    cu += s(2 * j);
    cv += s(2 * j + 1);
  }
  const double w = 1.0 / n_;
  cu *= w;
  cv *= w;

  if (mode_ == Mode::Centroid) {
    if (axis_ == 2) {
      eta(0) = cu;
      eta(1) = cv;
      for (int j = 0; j < n_; ++j) {
        jac(0, 2 * j) = w;
        jac(1, 2 * j + 1) = w;
      }
    } else {
      eta(0) = axis_ == 0 ? cu : cv;
      for (int j = 0; j < n_; ++j) jac(0, 2 * j + axis_) = w;
    }
    return FeatureStatus::Ok;
  }

  const double du = cu - bias_u_, dv = cv - bias_v_;
  const double rho = std::hypot(du, dv);
  eta(0) = rho;
  if (rho < kCoincidentPx) return FeatureStatus::Degenerate;  // gradient undefined at c = e
  for (int j = 0; j < n_; ++j) {
    jac(0, 2 * j) = w * du / rho;
    jac(0, 2 * j + 1) = w * dv / rho;
  }
  return FeatureStatus::Ok;
}

}  // namespace softservo::features
