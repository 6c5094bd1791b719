#include "estimators/rls_estimator.hpp"

#include <cmath>

namespace softservo::estimators {

// The rule's keys (forgetting, covariance), then the shared ones.
struct RlsOptions {
  double forgetting = 0.0;
  double covariance = 0.0;
  OnlineSettings online;
  static const SettingsSpec<RlsOptions>& spec();
};

const SettingsSpec<RlsOptions>& RlsOptions::spec() {
  using S = RlsOptions;
  static const auto spec = [] {
    SettingsSpec<S> s;
    s.field("forgetting", &S::forgetting)
        .def(0.995)
        .range_open_closed(0.0, 1.0)
        .doc(
            "forgetting factor λ per informative sample: memory ≈ 1/(1 − λ) samples; 1 = no "
            "forgetting (ordinary recursive least squares)");
    s.field("covariance", &S::covariance)
        .def(100.0)
        .above(0.0)
        .doc(
            "initial covariance P(0) = covariance·I of the normalised regressor (large = trust "
            "Â(0) little), and the wind-up cap: trace P ≤ n·covariance (n robot coordinates)");
    s.include(&S::online, OnlineSettings::spec());
    return s;
  }();
  return spec;
}

std::vector<ParamSpec> RlsEstimator::params() { return RlsOptions::spec().params(); }

RlsEstimator::RlsEstimator(const Context& ctx) : RlsEstimator(ctx, ctx.params.as<RlsOptions>()) {}

RlsEstimator::RlsEstimator(const Context& ctx, const RlsOptions& c)
    : OnlineEstimator(ctx, c.online, "rls"), lambda_(c.forgetting), p0_(c.covariance) {
  P_ = p0_ * Matrix::Identity(n_, n_);
  phi_ = Pphi_ = k_ = Vector::Zero(n_);
  y_ = e_ = Ak_ = Vector::Zero(m_);
}

void RlsEstimator::restart() { P_ = p0_ * Matrix::Identity(n_, n_); }

RuleStep RlsEstimator::correct(VectorCRef deta_f, VectorCRef dx_f, double max_norm, int /*cycles*/, double weight) {
  // A secant below the dead zone (w < 1, snr_weight.hpp) takes w of the
  // full step, and its information counts w of a sample:
  //
  //   k = P φ / (λ + φᵀ P φ),  Â ← Â + w (y − Â φ) kᵀ,  P ← (P − w k φᵀ P) / λ^w
  //
  // Textbook weighted least squares (gain w P φ / (λ + w φᵀ P φ)) is not
  // this: while P is large its gain stays near a full step for any w, so one
  // weak pair of mostly noise set Â — at rest under 1 px ‖Â‖ grew 5.4× in
  // 60 s (methods_online_estimators). The fractional step moves Â by at most
  // w of the error along φ, like Broyden's w Γ: the noise it carries in is
  // ∝ w ν/‖δx‖ = S²/(k² ν ‖δx‖), which falls with S faster than its signal
  // w S/‖δx‖. P shrinks by w of the full reduction (still positive: w ≤ 1)
  // and forgets λ^w, so memory still counts full samples' worth.
  if (!(weight > 0.0)) return RuleStep::Skipped;
  const double lambda = weight == 1.0 ? lambda_ : std::pow(lambda_, weight);
  const double step = dx_f.norm();
  phi_ = dx_f / step;
  y_ = deta_f / step;
  Pphi_.noalias() = P_ * phi_;
  const double denom = lambda_ + phi_.dot(Pphi_);
  if (!(denom > 0.0) || !std::isfinite(denom)) return RuleStep::Skipped;
  k_ = Pphi_ / denom;
  if (weight != 1.0) k_ *= weight;
  e_ = y_;
  e_.noalias() -= A_ * phi_;
  if (max_norm > 0.0) {
    // ‖Â + e kᵀ‖² = ‖Â‖² + 2 eᵀ Â k + ‖e‖² ‖k‖²
    Ak_.noalias() = A_ * k_;
    const double n = A_.norm();
    if (n * n + 2.0 * e_.dot(Ak_) + e_.squaredNorm() * k_.squaredNorm() > max_norm * max_norm) return RuleStep::Skipped;
  }
  A_.noalias() += e_ * k_.transpose();
  P_.noalias() -= k_ * Pphi_.transpose();  // k already carries w
  P_ /= lambda;
  for (int i = 0; i < n_; ++i)  // keep P symmetric against rounding (in place, no temporary)
    for (int j = i + 1; j < n_; ++j) P_(i, j) = P_(j, i) = 0.5 * (P_(i, j) + P_(j, i));
  RuleStep result = RuleStep::Updated;
  const double cap = n_ * p0_;                   // P is n × n: one regressor entry per robot coordinate
  if (const double tr = P_.trace(); tr > cap) {  // wind-up
    P_ *= cap / tr;
    result = RuleStep::Bounded;
  }
  return result;
}

}  // namespace softservo::estimators
