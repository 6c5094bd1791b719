#include "estimators/least_squares_fit.hpp"

#include <softservo/error.hpp>

#include <Eigen/SVD>

#include <cmath>
#include <limits>
#include <string>

namespace softservo::estimators {

FitResult fit_least_squares(const PolynomialRegressor& regressor, const IdentificationData& data,
                            const FitOptions& options) {
  const int m = regressor.task_dim(), n = regressor.robot_dim(), l = regressor.parameter_count();
  const int N = static_cast<int>(data.size());
  if (N == 0) throw Error("least squares: no samples");
  Matrix W(static_cast<Eigen::Index>(m) * N, l);
  Vector eta(static_cast<Eigen::Index>(m) * N);
  for (int k = 0; k < N; ++k) {
    const Vector& x = data.xs()[k];
    const Vector& e = data.etas()[k];
    if (x.size() != n || e.size() != m)
      throw Error("least squares: sample " + std::to_string(k) + " has the wrong size (m = " + std::to_string(m) +
                  ", n = " + std::to_string(n) + ")");
    if (!x.allFinite() || !e.allFinite()) throw Error("least squares: sample " + std::to_string(k) + " is not finite");
    regressor.regressor(x, W.block(static_cast<Eigen::Index>(m) * k, 0, m, l));
    eta.segment(static_cast<Eigen::Index>(m) * k, m) = e;
  }

  Eigen::BDCSVD<Matrix> svd(W, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Vector& sigma = svd.singularValues();
  const double smax = sigma.size() ? sigma(0) : 0.0;
  const double smin = sigma.size() ? sigma(sigma.size() - 1) : 0.0;
  FitResult result;
  result.samples = N;
  // with fewer equations than parameters the thin SVD has < l values: singular
  const bool full = sigma.size() == l && smin > options.rank_tolerance * smax;
  result.condition = (full && smin > 0.0) ? smax / smin : std::numeric_limits<double>::infinity();
  const Vector Uty = svd.matrixU().transpose() * eta;
  Vector scaled(sigma.size());
  if (!(smax > 0.0)) {  // W⃗ = 0: nothing to fit
    scaled.setZero();
    result.regularised = true;
  } else if (full) {
    scaled = Uty.cwiseQuotient(sigma);  // eq. (8)
  } else {
    const double lambda = options.regularisation * smax;  // Tikhonov [27]
    for (Eigen::Index i = 0; i < sigma.size(); ++i)
      scaled(i) = sigma(i) / (sigma(i) * sigma(i) + lambda * lambda) * Uty(i);
    result.regularised = true;
  }
  result.b = svd.matrixV() * scaled;
  result.residual_rms = std::sqrt((W * result.b - eta).squaredNorm() / static_cast<double>(eta.size()));
  return result;
}

}  // namespace softservo::estimators
