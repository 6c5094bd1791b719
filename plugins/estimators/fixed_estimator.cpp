#include "estimators/fixed_estimator.hpp"

#include "estimators/matrix_param.hpp"

#include <softservo/settings.hpp>

namespace softservo::estimators {

namespace {

struct FixedSettings {
  Rows matrix;
  static const SettingsSpec<FixedSettings>& spec() {
    static const auto spec = [] {
      SettingsSpec<FixedSettings> s;
      s.field("matrix", &FixedSettings::matrix)
          .required()
          .unit("η unit / x unit")
          .doc(
              "the constant Jacobian Â: m rows (feature values) of n numbers (robot coordinates), row-major (row i = "
              "∂η_i/∂x)");
      return s;
    }();
    return spec;
  }
};

}  // namespace

std::vector<ParamSpec> FixedEstimator::params() { return FixedSettings::spec().params(); }

FixedEstimator::FixedEstimator(const Context& ctx)
    : A_(matrix_from_rows(ctx.params.as<FixedSettings>().matrix, ctx.task_dim, ctx.robot_coordinates(), "matrix")) {
  if (!A_.allFinite()) throw ConfigError("matrix", "matrix must be finite");
}

}  // namespace softservo::estimators
