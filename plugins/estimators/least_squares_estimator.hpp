// Estimator `least_squares` — the paper's offline method (eqs. 5–8):
// η ≈ W(x) b with a polynomial regressor declared in the pipeline
// (`degrees`, see polynomial_regressor.hpp; eq. 30 is
// degrees = [[3, 2], [2, 3]]), b̂ identified beforehand from testing
// deformations, and online Â = ∂(W(x) b̂)/∂x at the current x.
//
// b̂ comes from `file` (written by `softservo identify CONFIG --out FILE`,
// relative paths resolved against the pipeline file's directory) or inline
// from `parameters`. The identification is this component's own
// (softservo::Identifiable): built with Context::identifying it needs neither,
// and after begin_identification() it commands a Lissajous motion of
// amplitude identify_amplitude around the start for identify_duration seconds
// (identification_motion.hpp) while recording (identification_recorder.hpp);
// finish_identification() runs fit_least_squares() with Tikhonov when W⃗ᵀW⃗
// is singular (least_squares_fit.hpp, `regularisation`) and writes the
// parameter file (parameter_file.hpp).
//
// No online learning: the model is as good as the dataset was rich
// (the paper's LS curve in Fig. 8).
#pragma once

#include "estimators/identification_recorder.hpp"
#include "estimators/least_squares_fit.hpp"
#include "estimators/polynomial_regressor.hpp"

#include <softservo/estimator.hpp>
#include <softservo/identifiable.hpp>
#include <softservo/params.hpp>

#include <optional>
#include <string>
#include <vector>

namespace softservo::estimators {

// The identification settings of the [estimator] table.
struct IdentifySettings {
  PolynomialRegressor regressor;
  Vector amplitude;  // x units, m entries
  double frequency_hz = 0.1;
  double duration_s = 40.0;
  FitOptions fit;
};
// Reads the settings from least_squares's resolved parameters (m feature
// values, n robot coordinates).
// Throws ConfigError naming the key.
IdentifySettings identify_settings(const Params& params, int m, int n);

class LeastSquaresEstimator final : public Estimator, public Identifiable {
 public:
  explicit LeastSquaresEstimator(const Context& ctx);
  static std::vector<ParamSpec> params();

  void reset(VectorCRef eta0, VectorCRef x0) override;
  void update(const EstimatorInput& in) override;
  const Matrix& jacobian() const override { return A_; }
  // True only during identification: the testing deformations.
  bool exploring(VectorRef u) override;

  double begin_identification() override;
  std::string finish_identification(const std::string& path) override;

  const Vector& parameters() const { return b_; }

 private:
  PolynomialRegressor regressor_;
  IdentifySettings identify_;
  double period_;
  Vector eta_periods_;                              // Context::eta_periods, for the recorder
  Vector b_;                                        // zero while identifying without a model yet
  Matrix A_;                                        // identity while identifying: never used for control, only logged
  std::optional<IdentificationRecorder> recorder_;  // engaged by begin_identification()
};

}  // namespace softservo::estimators
