#include "controllers/velocity_limit.hpp"

#include <softservo/linalg.hpp>

#include <limits>

namespace softservo::controllers {

VelocityLimit::VelocityLimit(Vector limits) : limits_(std::move(limits)), effective_(limits_) {
  for (Eigen::Index i = 0; i < effective_.size(); ++i)
    if (!(effective_(i) > 0.0)) effective_(i) = std::numeric_limits<double>::infinity();
}

double VelocityLimit::apply(VectorRef u) const { return scale_into_limits(u, effective_); }

}  // namespace softservo::controllers
