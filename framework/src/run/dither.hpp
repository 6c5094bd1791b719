// Persistent excitation under noise: a small dither added to the control
// law's command (the control stage, docs/architecture.md §1; docs/methods.md,
// "Persistent excitation").
//
// An online estimator learns Â only along the directions the robot moves.
// Without noise every cycle's motion is informative, however slow; under
// noise a secant counts in proportion to its signal-to-noise ratio squared
// (plugins/estimators/snr_weight.hpp), so a coordinate the law barely moves
// keeps the column the noisy test motions gave it. The dither moves each
// coordinate i by
//
//   d_i(t) = g_i · a_i · sin(2π f (1 + i/2) t),   a_i = `dither` × max |u_i| of the test motions
//
// (distinct frequencies, so the coordinates are excited independently, as
// slow motion's turning does). Its envelope g_i ∈ [0, 1] follows, at one
// full ramp per `window` s (no jump in u):
//   * 0 while the noise of η is below `dither_noise` tolerances: without
//     noise the motion alone teaches Â, and a converging noise-free run is
//     the same, bit for bit. The noise is the median of the second
//     differences of the last 31 fresh η (robust to the one jump where the
//     law takes over), in tolerances;
//   * 1 − |ū_i|/a_i, ū_i the law's own |u_i| low-passed over 1/f: a
//     coordinate the law already moves faster needs none;
//   * 0 while the run makes progress: the mean error of a `window` (the
//     progress monitor's, 1 s) fell by `dither_stall` (10 %) or more from
//     the window before's. A noisy run that converges briskly (12-33 % a
//     second: rls and sliding_window on beam_s_bend at 0.5 px) is left as
//     it is; one whose error creeps down at 1-3 % a second while a
//     coordinate stays unexcited (sliding_window, seed 1) is not;
//   * faded out within 2–4 tolerances of the target, where Â no longer
//     steers anything.
// The dither goes through the same bounds as the law's command (the
// near-singular bound, safety's limits). Logged as `dither`, ‖d‖.
#pragma once

#include "config/pipeline_config.hpp"
#include "softservo/types.hpp"

#include <array>

namespace softservo::host {

class Dither {
 public:
  // n robot coordinates, the tolerance and the period of each η
  // coordinate (empty: none is an angle). Allocates everything.
  void configure(const ProgressSettings& s, const Vector& tolerance, const Vector& periods, double dt, int n);

  // [loop] The initialisation phase's command of this cycle: its largest
  // |u_i| sets the amplitude.
  void explored(VectorCRef u);
  // [loop] A fresh, valid η: the noise statistic.
  void observe(VectorCRef eta);
  // [loop] A control-phase cycle: adds the dither to the law's command u.
  void apply(double t, VectorCRef err, VectorRef u);
  // [loop] A cycle without the law (exploring, holding): the envelope falls to 0.
  void pause();

  // ‖d‖ of this cycle (0 when none was added).
  double last() const { return last_; }
  // The noise of η in tolerances (0 until 31 fresh samples).
  double noise() const { return noise_; }

 private:
  static constexpr int kSamples = 31;
  double amplitude_ = 0.0, frequency_ = 0.0, noise_gate_ = 0.0, dt_ = 0.0;
  Vector tol_, periods_, peak_, envelope_, law_speed_, d_, eta_prev_, step_prev_, step_;
  std::array<double, kSamples> ring_{}, sorted_{};
  int fresh_ = 0;
  double noise_ = 0.0, last_ = 0.0;
  // The stall judgement: the mean error (tolerances) of each window against the one before.
  double stall_ = 0.0, error_sum_ = 0.0, previous_error_ = -1.0;
  int window_cycles_ = 1, cycles_ = 0;
  double ramp_rate_ = 1.0;  // envelope change per second
  bool stalled_ = false;
};

}  // namespace softservo::host
