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
//   * under noise, a secant over several cycles instead of none: a pair the
//     dead zone refuses is not thrown away but added to the next, so
//     Σδη_f, Σδx_f grow with the motion while their noise stays that of a
//     difference of two filtered levels (bounded, noise_estimator.hpp); once
//     the sum clears the dead zone the rule gets it as one pair spanning k
//     cycles. Near the target, where one cycle's flow is far below a pixel,
//     the estimate keeps learning instead of freezing at Â(0). A sum older
//     than `secant_horizon` s is dropped (the plant may have changed).
//     A secant that reaches `secant_horizon` without clearing the dead zone
//     is not dropped either but applied with a weight, its signal-to-noise
//     ratio squared: w = (S / (dead_zone · ν))², S the part of its
//     excitation the noise does not explain (snr_weight.hpp). A pair that
//     clears the dead zone, and every pair without noise, has w = 1: the
//     rule applies it as before; a weak one moves Â by w of a full step, so
//     a slow, noisy motion still teaches Â over many horizons instead of
//     never (docs/methods.md, "Learning under noise").
//     With the dead zone on, no rule gets a pair before the noise has been
//     measured on 8 fresh samples: the very first δη could be pure noise over a tiny δx
//     (a 30 fps camera's first frame: 1 px over 8 µm moved Broyden's Â 10 %
//     per cycle until its bound). Those cycles are summed into the secant,
//     not lost;
//   * the absolute bound on ‖Â‖_F (`max_norm`) the rule must respect: given,
//     or 10 × ‖Â‖ when the initialisation phase hands over (10 × ‖Â(0)‖ for
//     a given Â(0) without one); none before (an identity or random Â(0)
//     carries no scale);
//   * the flow error ‖z − η̇‖ = ‖Â δx_f − δη_f‖/δt with the Â the law used
//     this cycle (eq. 31), which slow motion and `ensemble` judge by.
//
//   * a provisional Â (a column the test motions left below their noise,
//     initialisation_phase.hpp) is measured again, by the same test motions
//     about the current pose, once the robot has moved `relearn_steps` test
//     steps from where they ran; at most `max_relearns` times a run.
//
// Log columns: flow_error (η units/s), exploring (1 while the initialisation
// runs), updated (1 = the rule applied, 2 = applied but bounded, 0 = skipped),
// noise (ν, η units), weight (the SNR weight of the last pair applied),
// provisional (1 while Â has a column the test motions did not resolve), snr
// (the weakest column's signal-to-noise ratio in the last test motions, inf
// without noise), then the rule's own columns.
#pragma once

#include "estimators/initial_matrix.hpp"
#include "estimators/initialisation_phase.hpp"
#include "estimators/noise_estimator.hpp"

#include <softservo/estimator.hpp>
#include <softservo/lowpass_filter.hpp>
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
  double secant_horizon = 0.0;
  int noise_window = 0;
  double max_norm = 0.0;
  InitialisationSettings phase;
  static const SettingsSpec<OnlineSettings>& spec();
};

// What one application of an update rule did.
enum class RuleStep { Updated, Bounded, Skipped };

class OnlineEstimator : public Estimator, public Relearnable {
 public:
  void reset(VectorCRef eta0, VectorCRef x0) final;
  void update(const EstimatorInput& in) final;
  const Matrix& jacobian() const final { return A_; }
  bool exploring(VectorRef u) final { return phase_.command(u); }
  // [loop] The initialisation phase again, about the current x (the test
  // motions, or slow motion); Â is kept until it overwrites it. False when
  // no initialisation phase is configured.
  bool relearn(VectorCRef eta, VectorCRef x) final;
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

  // [loop] The rule: corrects A_ from one informative, filtered pair that
  // spans `cycles` loop cycles (1, or more for a secant accumulated under
  // noise), weighted by `weight` ∈ (0, 1]: 1 = a full step (every pair
  // without noise, and every one that clears the dead zone), less for a
  // secant whose signal the noise blurs (snr_weight.hpp). It must not take
  // ‖A_‖_F above max_norm (> 0; 0 = no bound), no allocation.
  virtual RuleStep correct(VectorCRef deta_f, VectorCRef dx_f, double max_norm, int cycles, double weight) = 0;
  // Called by reset() after A_ = Â(0): the rule clears its own state.
  virtual void restart() {}
  virtual std::vector<std::string> rule_log_columns() const { return {}; }
  virtual void rule_log_values(VectorRef /*out*/) const {}

  int m_;  // feature values: Â's rows
  int n_;  // robot coordinates: Â's columns, δx's entries
  double period_;
  Matrix A_;

 private:
  // The secant under way: sums of the refused pairs (see the header comment).
  void clear_secant();
  // Adds this cycle's filtered pair to the secant and hands the sum to the
  // rule once it clears the dead zone.
  void correct_from_secant(const Vector& deta_f, const Vector& dx_f, bool slow_motion);
  // The secant at the end of its horizon, below the dead zone: applied with
  // its SNR weight (snr_weight.hpp).
  void correct_weighted(bool slow_motion);

  double min_step_, dead_zone_, max_norm_given_;
  int secant_cycles_max_;
  bool initial_given_;
  Matrix A0_;
  LowPassFilter deta_filter_, dx_filter_;
  NoiseEstimator noise_;
  InitialisationPhase phase_;
  Vector predicted_, flow_;
  Vector secant_deta_, secant_dx_, predicted_secant_;
  Vector flow_average_;  // Â δx_f − δη_f per second, averaged (B1's criterion)
  int secant_cycles_ = 0;
  double max_norm_ = 0.0;
  double flow_error_ = 0.0;
  double noise_norm_ = 0.0;
  double level_noise_ = 0.0;   // noise of a difference of two filtered levels of η (a secant, an average)
  double first_weight_ = 1.0;  // weight of the filter's first sample in δη_f
  RuleStep last_step_ = RuleStep::Skipped;
  double last_weight_ = 0.0;  // the weight of the last pair the rule got (logged)
  int relearns_left_ = 0;     // of a provisional Â (the phase's max_relearns at reset)
};

}  // namespace softservo::estimators
