#include "estimators/broyden_estimator.hpp"

#include <softservo/settings.hpp>

#include <algorithm>
#include <cmath>

namespace softservo::estimators {

namespace {
constexpr int kMaxSecantCycles = 10;
}  // namespace

// The rule's keys (gain, max_correction), then the shared ones.
struct BroydenOptions {
  double gain = 0.0;
  double max_correction = 0.0;
  OnlineSettings online;
  static const SettingsSpec<BroydenOptions>& spec();
};

const SettingsSpec<BroydenOptions>& BroydenOptions::spec() {
  using S = BroydenOptions;
  static const auto spec = [] {
    SettingsSpec<S> s;
    s.field("gain", &S::gain)
        .def(0.01)
        .range_open_closed(0.0, 1.0)
        .doc(
            "Broyden gain Γ of eq. (9): 1 = follow each observation fully, small = smooth, "
            "noise-rejecting estimate (the paper uses 0.01)");
    s.field("max_correction", &S::max_correction)
        .def(0.1)
        .above(0.0)
        .doc(
            "bound on one update's correction, as a fraction of ‖Â‖_F (guards the small-δx / "
            "large-δη case); max_norm bounds ‖Â‖_F itself");
    s.include(&S::online, OnlineSettings::spec());
    return s;
  }();
  return spec;
}

std::vector<ParamSpec> BroydenEstimator::params() { return BroydenOptions::spec().params(); }

BroydenEstimator::BroydenEstimator(const Context& ctx) : BroydenEstimator(ctx, ctx.params.as<BroydenOptions>()) {}

BroydenEstimator::BroydenEstimator(const Context& ctx, const BroydenOptions& c)
    : OnlineEstimator(ctx, c.online, "broyden") {
  settings_.gain = c.gain;
  gain_ = c.gain;
  settings_.min_step = c.online.min_step;
  settings_.max_correction = c.max_correction;
  innovation_ = Vector::Zero(m_);
}

RuleStep BroydenEstimator::correct(VectorCRef deta_f, VectorCRef dx_f, double max_norm, int cycles, double weight) {
  settings_.max_norm = max_norm;
  // A secant over k cycles stands for k per-cycle steps along about the same
  // δx, which would shrink the innovation along it by (1 − Γ)^k; but it is
  // one noisy pair, not k, so it counts for at most kMaxSecantCycles of them
  // (with the full (1 − Γ)^k, fig15b's small angle rows went ill-conditioned).
  // A secant the dead zone held back for its whole horizon comes with its SNR
  // weight w < 1 (snr_weight.hpp): w of that step. (w = 1: unchanged, bit for bit.)
  settings_.gain = weight * (1.0 - std::pow(1.0 - gain_, std::clamp(cycles, 1, kMaxSecantCycles)));
  switch (broyden_update(A_, deta_f, dx_f, settings_, innovation_)) {
    case BroydenStep::Updated:
      return RuleStep::Updated;
    case BroydenStep::Bounded:
      return RuleStep::Bounded;
    default:
      return RuleStep::Skipped;
  }
}

}  // namespace softservo::estimators
