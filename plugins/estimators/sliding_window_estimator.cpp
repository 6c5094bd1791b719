#include "estimators/sliding_window_estimator.hpp"

#include <cmath>

namespace softservo::estimators {

// The rule's keys (window, regularisation), then the shared ones.
struct SlidingWindowOptions {
  int window = 0;
  double regularisation = 0.0;
  OnlineSettings online;
  static const SettingsSpec<SlidingWindowOptions>& spec();
};

const SettingsSpec<SlidingWindowOptions>& SlidingWindowOptions::spec() {
  using S = SlidingWindowOptions;
  static const auto spec = [] {
    SettingsSpec<S> s;
    s.field("window", &S::window)
        .def(std::int64_t{250})
        .range(2, 100000)
        .doc("informative samples the least squares runs over (the last N; at 250 Hz, 250 ≈ 1 s of motion)");
    s.field("regularisation", &S::regularisation)
        .def(1.0)
        .above(0.0)
        .doc(
            "μ, the pull towards the previous estimate, in samples' worth: keeps unexplored "
            "directions of Â where they were (a bias of μ/N)");
    s.include(&S::online, OnlineSettings::spec());
    return s;
  }();
  return spec;
}

std::vector<ParamSpec> SlidingWindowEstimator::params() { return SlidingWindowOptions::spec().params(); }

SlidingWindowEstimator::SlidingWindowEstimator(const Context& ctx)
    : SlidingWindowEstimator(ctx, ctx.params.as<SlidingWindowOptions>()) {}

SlidingWindowEstimator::SlidingWindowEstimator(const Context& ctx, const SlidingWindowOptions& c)
    : OnlineEstimator(ctx, c.online, "sliding_window"),
      window_(c.window),
      mu_(c.regularisation),
      llt_(ctx.robot_coordinates()) {
  // φ = δx/‖δx‖ ∈ R^n, y = δη/‖δx‖ ∈ R^m: Σ y φᵀ is m × n, Σ φ φᵀ and M are n × n.
  phis_ = Matrix::Zero(n_, window_);
  ys_ = Matrix::Zero(m_, window_);
  S_yphi_ = Matrix::Zero(m_, n_);
  S_phiphi_ = M_ = Matrix::Zero(n_, n_);
  B_ = Matrix::Zero(n_, m_);
  phi_ = Vector::Zero(n_);
  y_ = Vector::Zero(m_);
  llt_.compute(Matrix::Identity(n_, n_));  // sizes its storage before the loop
}

void SlidingWindowEstimator::restart() {
  count_ = head_ = since_recompute_ = 0;
  S_yphi_.setZero();
  S_phiphi_.setZero();
}

void SlidingWindowEstimator::recompute_sums() {
  S_yphi_.noalias() = ys_.leftCols(count_) * phis_.leftCols(count_).transpose();
  S_phiphi_.noalias() = phis_.leftCols(count_) * phis_.leftCols(count_).transpose();
  since_recompute_ = 0;
}

RuleStep SlidingWindowEstimator::correct(VectorCRef deta_f, VectorCRef dx_f, double max_norm, int /*cycles*/,
                                         double weight) {
  // Weighted least squares: the sample enters the sums with weight w, as
  // √w φ and √w y (w = 1: the plain rule, exactly).
  const double step = weight == 1.0 ? dx_f.norm() : dx_f.norm() / std::sqrt(weight);
  phi_ = dx_f / step;
  y_ = deta_f / step;
  if (count_ == window_) {  // the oldest sample leaves the window
    S_yphi_.noalias() -= ys_.col(head_) * phis_.col(head_).transpose();
    S_phiphi_.noalias() -= phis_.col(head_) * phis_.col(head_).transpose();
  }
  phis_.col(head_) = phi_;
  ys_.col(head_) = y_;
  head_ = (head_ + 1) % window_;
  count_ = std::min(count_ + 1, window_);
  if (++since_recompute_ >= window_ && count_ == window_) {
    recompute_sums();  // the ring is full: the sums from scratch, against drift
  } else {
    S_yphi_.noalias() += y_ * phi_.transpose();
    S_phiphi_.noalias() += phi_ * phi_.transpose();
  }
  // Âᵀ = M⁻¹ (Σ y φᵀ + μ Â_prev)ᵀ with M = Σ φ φᵀ + μ I (symmetric)
  M_ = S_phiphi_;
  M_.diagonal().array() += mu_;
  llt_.compute(M_);
  if (llt_.info() != Eigen::Success) return RuleStep::Skipped;
  B_ = S_yphi_.transpose();
  B_.noalias() += mu_ * A_.transpose();
  llt_.solveInPlace(B_);
  if (!B_.allFinite()) return RuleStep::Skipped;
  if (max_norm > 0.0 && B_.norm() > max_norm) return RuleStep::Skipped;
  A_ = B_.transpose();
  return RuleStep::Updated;
}

}  // namespace softservo::estimators
