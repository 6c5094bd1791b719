// What the online estimators (broyden, rls, sliding_window) share, so each
// of them is only its update rule:
//
//   * Â(0) (initial_matrix.hpp) and the Appendix's initialisation phase,
//     slow motion or test motions (initialisation_phase.hpp);
//   * one first-order low-pass filter (`filter_cutoff`) on both δη and δx,
//     which keeps the pair in phase: δη_f = A δx_f for a locally linear plant;
//   * the guards that decide whether an observation carries information:
//     skip it when non-finite, when ‖δx_f‖ < `min_step`, and — the
//     noise-aware dead zone — when the excitation, the larger of ‖δη_f‖ and
//     ‖Â δx_f‖, is below `dead_zone` × ν, ν the measurement noise that
//     reaches δη_f (measured online, noise_estimator.hpp). Without noise
//     ν = 0 and the dead zone is empty;
//   * the absolute bound on ‖Â‖_F (`max_norm`) the rule must respect: given,
//     or 10 × ‖Â‖ when the initialisation phase hands over (10 × ‖Â(0)‖ for
//     a given Â(0) without one); none before (an identity or random Â(0)
//     carries no scale);
//   * the flow error ‖z − η̇‖ = ‖Â δx_f − δη_f‖/δt with the Â the law used
//     this cycle (eq. 31), which slow motion and `ensemble` judge by.
//
// Log columns: flow_error (η units/s), exploring (1 while the initialisation
// runs), updated (1 = the rule applied, 2 = applied but bounded, 0 = skipped),
// noise (ν, η units), then the rule's own columns.
#pragma once

#include "estimators/initial_matrix.hpp"
#include "estimators/initialisation_phase.hpp"
#include "estimators/lowpass_filter.hpp"
#include "estimators/noise_estimator.hpp"

#include <softservo/estimator.hpp>
#include <softservo/settings.hpp>

#include <string>
#include <vector>

namespace softservo::estimators {

// The shared parameters: initial matrix, filter, guards, initialisation
// phase. A rule's settings struct declares its own keys first and then
// include()s these, so `inspect` lists the rule's keys on top.
struct OnlineSettings {
  InitialMatrixSettings initial;
  double filter_cutoff = 0.0;
  double min_step = 0.0;
  double dead_zone = 0.0;
  int noise_window = 0;
  double max_norm = 0.0;
  InitialisationSettings phase;
  static const SettingsSpec<OnlineSettings>& spec();
};

// What one application of an update rule did.
enum class RuleStep { Updated, Bounded, Skipped };

class OnlineEstimator : public Estimator {
 public:
  void reset(VectorCRef eta0, VectorCRef x0) final;
  void update(const EstimatorInput& in) final;
  const Matrix& jacobian() const final { return A_; }
  bool exploring(VectorRef u) final { return phase_.command(u); }
  std::vector<std::string> log_columns() const final;
  void log_values(VectorRef out) const final;

  // The flow error ‖z − η̇‖ of the last update (η units per second).
  double flow_error() const { return flow_error_; }
  // ν: the noise measured in the filtered δη of the last update (η units).
  double noise() const { return noise_norm_; }
  const Matrix& initial_matrix() const { return A0_; }

 protected:
  // `name` only names the estimator in a configuration error.
  OnlineEstimator(const Context& ctx, const OnlineSettings& s, const std::string& name);

  // [loop] The rule: corrects A_ from one informative, filtered pair. It
  // must not take ‖A_‖_F above max_norm (> 0; 0 = no bound), no allocation.
  virtual RuleStep correct(VectorCRef deta_f, VectorCRef dx_f, double max_norm) = 0;
  // True for a rule that may take a whole step on one sample (rls,
  // sliding_window: with P large, one sample sets Â): it gets no sample
  // before the noise has been measured once, because the very first δη
  // could be pure noise over a tiny δx. Broyden's step is Γ-small and
  // bounded, so it keeps eq. 9 from the first cycle.
  virtual bool waits_for_noise_estimate() const { return false; }
  // Called by reset() after A_ = Â(0): the rule clears its own state.
  virtual void restart() {}
  virtual std::vector<std::string> rule_log_columns() const { return {}; }
  virtual void rule_log_values(VectorRef /*out*/) const {}

  int m_;
  double period_;
  Matrix A_;

 private:
  double min_step_, dead_zone_, max_norm_given_;
  bool initial_given_;
  Matrix A0_;
  LowPassFilter deta_filter_, dx_filter_;
  NoiseEstimator noise_;
  InitialisationPhase phase_;
  Vector predicted_, flow_;
  double max_norm_ = 0.0;
  double flow_error_ = 0.0;
  double noise_norm_ = 0.0;
  double first_weight_ = 1.0;  // weight of the filter's first sample in δη_f
  RuleStep last_step_ = RuleStep::Skipped;
};

}  // namespace softservo::estimators
