#include "features/fourier_contour_feature.hpp"

#include <softservo/error.hpp>
#include <softservo/settings.hpp>

#include "features/feature_checks.hpp"

#include <cmath>
#include <string>

namespace softservo::features {

namespace {

struct FourierSettings {
  int harmonics;
  bool negative;
  double min_extent;

  static const SettingsSpec<FourierSettings>& spec() {
    using S = FourierSettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.field("harmonics", &S::harmonics)
          .def(std::int64_t{3})
          .range(1, 64)
          .doc("K: harmonics 1..K are returned (needs at least 2K + 1 points)");
      s.field("negative", &S::negative)
          .def(true)
          .doc(
              "also return c_-1..c_-K (4K values: Re c_k, Im c_k, Re c_-k, Im c_-k per k); they carry the "
              "outline's elongation. false: c_1..c_K only (2K values)");
      s.field("min_extent", &S::min_extent)
          .def(1.0)
          .at_least(0)
          .unit("px")
          .doc("an outline whose RMS radius about its mean is below this is flagged degenerate (collapsed)");
      return s;
    }();
    return spec;
  }
};

}  // namespace

std::vector<ParamSpec> FourierContourFeature::params() { return FourierSettings::spec().params(); }

FourierContourFeature::FourierContourFeature(const Context& ctx) {
  const auto conf = ctx.params.as<FourierSettings>();
  const int K = conf.harmonics;
  require_at_least_points(ctx, 3, "fourier_contour");
  n_ = ctx.feature_points;
  if (n_ < 2 * K + 1)
    throw ConfigError("harmonics", "fourier_contour: " + std::to_string(K) + " harmonics need at least " +
                                       std::to_string(2 * K + 1) + " points (N > 2K, or harmonic " + std::to_string(K) +
                                       " aliases another), the feature has " + std::to_string(n_) +
                                       "; use harmonics <= " + std::to_string((n_ - 1) / 2) + " or more points");
  min_extent_ = conf.min_extent;
  const int per = conf.negative ? 4 : 2;
  L_.setZero(per * K, 2 * n_);
  // Re c_k = (1/N) Σ (u cos θ − v sin θ), Im c_k = −(1/N) Σ (u sin θ + v cos θ), θ = 2π jk/N
  // (z = u − iv times e^{−iθ}); c_−k flips the sign of θ. jk is reduced mod N
  // first, so the angles are exact multiples of 2π/N.
  for (int k = 1; k <= K; ++k)
    for (int sign = 0; sign < (conf.negative ? 2 : 1); ++sign) {
      const int row = per * (k - 1) + 2 * sign;
      for (int j = 0; j < n_; ++j) {
        const long r = (static_cast<long>(j) * k) % n_;
        const double theta = (sign == 0 ? 2.0 : -2.0) * M_PI * static_cast<double>(r) / n_;
        const double c = std::cos(theta) / n_, sn = std::sin(theta) / n_;
        L_(row, 2 * j) = c;
        L_(row, 2 * j + 1) = -sn;
        L_(row + 1, 2 * j) = -sn;
        L_(row + 1, 2 * j + 1) = -c;
      }
    }
}

FeatureStatus FourierContourFeature::eval(VectorCRef s, VectorRef eta, MatrixRef jac) const {
  jac = L_;
  if (!s.allFinite()) {
    eta.setZero();
    return FeatureStatus::Degenerate;
  }
  eta.noalias() = L_ * s;
  // RMS radius about the mean point: Σ|z − z̄|² / N = Σ|z|²/N − |z̄|².
  double mu = 0.0, mv = 0.0;
  for (int j = 0; j < n_; ++j) {
    mu += s(2 * j);
    mv += s(2 * j + 1);
  }
  mu /= n_;
  mv /= n_;
  double spread = 0.0;
  for (int j = 0; j < n_; ++j) {
    const double du = s(2 * j) - mu, dv = s(2 * j + 1) - mv;
    spread += du * du + dv * dv;
  }
  const bool collapsed = !(spread / n_ >= min_extent_ * min_extent_) || spread == 0.0;
  return collapsed ? FeatureStatus::Degenerate : FeatureStatus::Ok;
}

}  // namespace softservo::features
