#include "estimators/least_squares_estimator.hpp"

#include "estimators/parameter_file.hpp"

#include <softservo/settings.hpp>

#include <cmath>
#include <filesystem>
#include <sstream>

namespace softservo::estimators {

namespace {

struct LeastSquaresSettings {
  Rows degrees;
  std::optional<std::string> file;
  std::optional<Doubles> parameters;
  PerCoordinate identify_amplitude;
  double identify_frequency;
  double identify_duration;
  double regularisation;
  static const SettingsSpec<LeastSquaresSettings>& spec();
};

PolynomialRegressor read_regressor(const Rows& rows, int m, int n) {
  std::vector<std::vector<int>> degrees;
  for (const auto& row : rows) {
    std::vector<int> r;
    for (double d : row) {
      if (d != std::floor(d)) throw ConfigError("degrees", "degrees must be whole numbers");
      r.push_back(static_cast<int>(d));
    }
    degrees.push_back(std::move(r));
  }
  if (static_cast<int>(degrees.size()) != m)
    throw ConfigError("degrees", "degrees must have m = " + std::to_string(m) + " rows (one per η coordinate)");
  for (const auto& row : degrees)
    if (static_cast<int>(row.size()) != n)
      throw ConfigError("degrees", "degrees must have n = " + std::to_string(n) +
                                       " entries per row (one per robot coordinate), got " +
                                       std::to_string(row.size()));
  try {
    return PolynomialRegressor(std::move(degrees));
  } catch (const ConfigError&) {
    throw;
  } catch (const Error& e) {
    throw ConfigError("degrees", e.what());
  }
}

}  // namespace

IdentifySettings identify_settings(const Params& p, int m, int n) {
  const auto c = p.as<LeastSquaresSettings>();
  IdentifySettings s;
  s.regressor = read_regressor(c.degrees, m, n);
  s.amplitude = c.identify_amplitude.expand(n, "identify_amplitude");
  s.frequency_hz = c.identify_frequency;
  s.duration_s = c.identify_duration;
  s.fit.regularisation = c.regularisation;
  return s;
}

const SettingsSpec<LeastSquaresSettings>& LeastSquaresSettings::spec() {
  using S = LeastSquaresSettings;
  static const auto spec = [] {
    SettingsSpec<S> s;
    s.field("degrees", &S::degrees)
        .required()
        .range(0, 12)
        .doc(
            "regressor W(x) of eq. (5), m rows of n: row i, column j = highest power of x_j in the polynomial "
            "of η_i (each row also has a constant); eq. (30) is [[3, 2], [2, 3]]");
    s.field("file", &S::file)
        .doc("b̂ written by `softservo identify CONFIG --out FILE` (relative to the pipeline file)");
    s.field("parameters", &S::parameters)
        .range(-1e15, 1e15)
        .doc(
            "b̂ inline instead of `file`, in the regressor's order (η_0's constant, then its "
            "powers of x_0, x_1, ..., then η_1's ...)");
    s.field("identify_amplitude", &S::identify_amplitude)
        .def(Doubles{0.005})
        .above(0.0)
        .per_robot_coordinate()
        .unit("x unit")
        .doc(
            "identify: half-width of the testing-deformation box around the start, one value or "
            "one per robot coordinate");
    s.field("identify_frequency", &S::identify_frequency)
        .def(0.1)
        .above(0.0)
        .unit("Hz")
        .doc(
            "identify: base frequency of the Lissajous testing motion (coordinate i at "
            "f·(1 + 0.618·i))");
    s.field("identify_duration", &S::identify_duration)
        .def(40.0)
        .above(0.0)
        .unit("s")
        .doc("identify: how long the testing deformations run (sample count = duration / period)");
    s.field("regularisation", &S::regularisation)
        .def(1e-6)
        .above(0.0)
        .doc("identify: Tikhonov λ/σ_max used when W⃗ᵀW⃗ is singular (eq. 8 cannot be inverted)");
    return s;
  }();
  return spec;
}

std::vector<ParamSpec> LeastSquaresEstimator::params() { return LeastSquaresSettings::spec().params(); }

LeastSquaresEstimator::LeastSquaresEstimator(const Context& ctx)
    : identify_(identify_settings(ctx.params, ctx.task_dim, ctx.robot_coordinates())),
      period_(ctx.period),
      eta_periods_(ctx.eta_periods) {
  const auto c = ctx.params.as<LeastSquaresSettings>();
  const int m = ctx.task_dim, n = ctx.robot_coordinates();
  regressor_ = identify_.regressor;
  A_ = Matrix::Zero(m, n);
  if (ctx.identifying) {  // b̂ is what the run will produce: `file` may not exist yet
    b_ = Vector::Zero(regressor_.parameter_count());
    return;
  }
  const bool has_file = c.file.has_value(), has_inline = c.parameters.has_value();
  if (has_file == has_inline)
    throw ConfigError(has_file ? "parameters" : "file",
                      "least_squares needs b̂ from exactly one of `file` (see `softservo identify`) or "
                      "`parameters`");
  if (has_inline) {
    const Doubles& b = *c.parameters;
    if (static_cast<int>(b.size()) != regressor_.parameter_count())
      throw ConfigError("parameters", "parameters has " + std::to_string(b.size()) + " values, the degrees need " +
                                          std::to_string(regressor_.parameter_count()));
    b_ = Eigen::Map<const Vector>(b.data(), static_cast<Eigen::Index>(b.size()));
  } else {
    std::filesystem::path path = *c.file;
    if (path.is_relative() && !ctx.base_dir.empty()) path = std::filesystem::path(ctx.base_dir) / path;
    ParameterFile file;
    try {
      file = read_parameter_file(path.string());
    } catch (const Error& e) {
      throw ConfigError("file", e.what());
    }
    if (file.degrees != regressor_.degrees())
      throw ConfigError("file", path.string() + " was identified with other `degrees` than this estimator's");
    b_ = file.parameters;
  }
  if (!b_.allFinite()) throw ConfigError("parameters", "parameters must be finite");
  regressor_.jacobian(Vector::Zero(n), b_, A_);
}

void LeastSquaresEstimator::reset(VectorCRef eta0, VectorCRef x0) {
  if (recorder_) {
    recorder_->start(eta0, x0);
    A_.setIdentity();
    return;
  }
  regressor_.jacobian(x0, b_, A_);
}

void LeastSquaresEstimator::update(const EstimatorInput& in) {
  if (recorder_)
    recorder_->record(in);
  else if (in.x.allFinite())
    regressor_.jacobian(in.x, b_, A_);
}

bool LeastSquaresEstimator::exploring(VectorRef u) {
  if (!recorder_) return false;
  recorder_->velocity(u);
  return true;
}

double LeastSquaresEstimator::begin_identification() {
  recorder_.emplace(identify_.regressor.task_dim(), identify_.amplitude, identify_.frequency_hz, identify_.duration_s,
                    period_);
  recorder_->set_periods(eta_periods_);
  A_.setIdentity();
  return identify_.duration_s;
}

std::string LeastSquaresEstimator::finish_identification(const std::string& path) {
  if (!recorder_) throw Error("least_squares: finish_identification() without begin_identification()");
  const FitResult fit = fit_least_squares(identify_.regressor, recorder_->data(), identify_.fit);
  write_parameter_file(path, identify_.regressor, fit);
  std::ostringstream line;
  line << "identified " << fit.b.size() << " parameters from " << fit.samples << " samples ("
       << (fit.regularised ? "W'W singular: Tikhonov-regularised" : "full rank") << ", condition " << fit.condition
       << ", residual rms " << fit.residual_rms << ") -> " << path;
  return line.str();
}

}  // namespace softservo::estimators
