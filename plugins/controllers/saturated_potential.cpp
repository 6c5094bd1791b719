#include "controllers/saturated_potential.hpp"

#include <softservo/linalg.hpp>

#include <cmath>

namespace softservo::controllers {

void SaturatedPotential::gradient(VectorCRef error, VectorRef grad) const { saturate(error, slope_, limit_, grad); }

double SaturatedPotential::energy(VectorCRef error) const {
  double U = 0.0;
  for (Eigen::Index i = 0; i < error.size(); ++i) {
    const double r = limit_(i), e = std::fabs(error(i));
    U += slope_ * e <= r ? 0.5 * slope_ * e * e : r * e - r * r / (2.0 * slope_);
  }
  return U;
}

}  // namespace softservo::controllers
