// The Appendix's initialisation phase, shared by the online estimators
// (broyden, rls, sliding_window): while it runs, Estimator::exploring() tells
// the host to command test motion instead of the control law.
//
//   * "slow_motion" (Appendix, B1): move with v_slow (all coordinates at
//     once) while the estimator updates Â, until the flow error ‖z − η̇‖ with
//     z = Â ẋ (eq. 31) stays below `small_error` for `explore_hold` s — the
//     paper's criterion, judged on the flow error averaged over 0.25 s
//     (online_estimator.cpp) and above the noise that average keeps: the
//     threshold is small_error + the averaged flow's noise floor (0 without
//     noise, ~1 px/s at 1 px). One cycle's flow error cannot be used under
//     noise: at 1 px its floor, ~35 px/s, exceeds the whole flow of a
//     2 mm/s motion, so any Â would pass. With
//     explore_frequency f > 0 coordinate i follows v_slow_i·cos(2π f (1 + i/2) t):
//     it starts as the paper's all-coordinates-at-once motion, but turns its
//     direction so every column of Â gets excited and the robot oscillates
//     about the start instead of drifting away. f = 0 is the paper's
//     constant v_slow.
//   * "test_motions" (B2, local testing deformations): per axis j, move to
//     +test_step, hold `test_hold` s, move to −test_step, hold, move back to
//     the start. Axis j's way back overlaps axis j+1's way out (both at
//     the same speed, so they arrive together, and j+1's hold starts only
//     once j is home): n axes take n·(3 step lengths + 2 holds) + 1 step
//     length, where `test_time` (4 step lengths + 2 holds, the speed's
//     reference) would take n·test_time in sequence. Column j of Â is the central
//     difference (η(+) − η(−)) / (x_j(+) − x_j(−)), each end point the mean
//     over the second half of its hold: the object has settled, a 30 fps
//     camera has delivered a frame of the stopped object, and the noise
//     averages out. The estimator does not update meanwhile.
//     Under noise a column can be below what the holds resolve: at rest a
//     straight beam about to buckle answers a push evenly, so its column
//     is ~0 and the central difference is the noise's, wrong-signed as
//     often as not (beam_s_bend at 1 px: one start in four with the wrong
//     sign of det). Each column's signal-to-noise ratio is the part of
//     η(+) − η(−) outside the span of the other columns' (what sets the
//     sign of det and the smallest singular value) over the noise of that
//     difference (each hold's standard error: the noise of η the estimator
//     measures, over √ the hold's fresh frames); one below `min_snr` makes Â
//     *provisional*: the law takes it, and once the robot is
//     `relearn_steps` test steps from where the motions ran (where the
//     object has changed shape, and the weak direction may have woken up)
//     the estimator runs them again (OnlineEstimator), at most
//     `max_relearns` times. Without noise every column is resolved.
//
// Either phase gives up after `explore_timeout` s and hands over anyway; a
// test motion that does not arrive (a blocked robot) moves on to the next axis.
#pragma once

#include <softservo/estimator.hpp>
#include <softservo/settings.hpp>

#include <limits>
#include <string>

namespace softservo::estimators {

// The parameters `explore`, `v_slow`, `explore_frequency`, `small_error`,
// `explore_hold`, `explore_timeout`, `test_step`, `test_time`, `test_hold`.
struct InitialisationSettings {
  std::string explore;
  PerCoordinate v_slow;
  double explore_frequency = 0.0;
  double small_error = 0.0;
  double explore_hold = 0.0;
  double explore_timeout = 0.0;
  PerCoordinate test_step;
  double test_time = 0.0;
  double test_hold = 0.0;
  double min_snr = 0.0;
  double relearn_steps = 0.0;
  int max_relearns = 0;
  static const SettingsSpec<InitialisationSettings>& spec();
};

class InitialisationPhase {
 public:
  enum class Kind { None, SlowMotion, TestMotions };

  // m feature values, n robot axes (the test motions move each of the n,
  // the columns of Â are m long). Throws ConfigError on inconsistent
  // values. min_step: the smallest central-difference span that gives a column.
  InitialisationPhase(const InitialisationSettings& s, int m, int n, double min_step);

  void reset(VectorCRef x0);
  // The period of each η coordinate (Context::eta_periods; empty: none is
  // an angle): the test motions' ends are averaged and differenced the short
  // way round an angle's seam.
  void set_periods(VectorCRef periods) { periods_ = periods; }
  bool active() const { return active_; }
  Kind kind() const { return kind_; }
  // True while the test motions run: the estimator must not update Â.
  bool owns_estimate() const { return active_ && kind_ == Kind::TestMotions; }

  // [loop] Advances the phase with this cycle's observations; test motions
  // write a finished column into A. flow_error (averaged) and noise_flow,
  // the noise left in that average (η units/s),
  // and moving (‖δx_f‖ above the estimator's threshold) drive slow_motion.
  // Returns true on the cycle the phase ends.
  bool observe(const EstimatorInput& in, Matrix& A, double flow_error, double noise_flow, bool moving);

  // [loop] The command while the phase runs (Estimator::exploring()).
  bool command(VectorRef u) const;

  // [loop] The noise of η per frame, σ̂ per coordinate (η units; zero while
  // unknown), as the estimator measures it: the test motions judge their
  // columns by it.
  void note_noise(VectorCRef sigma) { sigma_ = sigma; }
  // The last test motions left a column below min_snr (see the header).
  bool provisional() const { return provisional_; }
  // The weakest column's signal-to-noise ratio in the last test motions
  // (+inf without noise, and before they have closed a column).
  double weakest_snr() const { return weakest_snr_; }
  // [loop] Â is provisional and x is relearn_steps test steps (on some axis)
  // from where the test motions ran: time to run them again.
  bool wants_relearn(VectorCRef x) const;
  int max_relearns() const { return max_relearns_; }

 private:
  enum class Leg { Plus, HoldPlus, Minus, HoldMinus, Back };
  bool observe_slow_motion(const EstimatorInput& in, double flow_error, double noise_flow, bool moving);
  bool observe_test_motions(const EstimatorInput& in, Matrix& A);
  // One cycle of the current leg of the test motions; true when the axis is
  // done (its last leg home).
  bool step_leg(const EstimatorInput& in, Matrix& A);
  // An end point of a leg reached: held (the mean η over the hold's second
  // half) or, without a hold, this cycle's η.
  void reach_end(const EstimatorInput& in, Leg hold, Leg next, Vector& eta_end, double& x_end);
  // Adds this cycle to the mean of a hold's second half; true when the hold is over.
  bool hold(const EstimatorInput& in);
  // The hold at −step is over: Â(0)'s column of this axis, then the next axis.
  void close_axis(const EstimatorInput& in, Matrix& A);
  // Every axis closed: each column's signal-to-noise ratio (see the header),
  // weakest_snr_ and provisional_.
  void judge_columns();
  void start_leg(Leg next, double t);
  bool finish();
  void add_held(VectorCRef eta);      // one hold sample into eta_sum_
  void mean_held(Vector& out) const;  // their mean
  // The squared standard error of that mean, per coordinate: σ̂² over the
  // hold's fresh frames.
  void held_noise(Vector& out) const;

  int n_;  // robot axes
  double min_step_;
  Kind kind_ = Kind::None;
  Vector v_slow_, test_step_, test_speed_;
  double explore_frequency_, small_error_, explore_hold_, explore_timeout_, test_time_, test_hold_;
  double min_snr_, relearn_steps_;
  int max_relearns_;
  bool active_ = false;
  double start_t_ = -1.0;        // loop time of the first cycle of the phase
  double below_since_t_ = -1.0;  // since when the flow error is below the threshold
  double t_now_ = 0.0;
  // test motions
  int axis_ = 0;
  int returning_axis_ = -1;  // the previous axis, still on its way back to its start (-1: none)
  Leg leg_ = Leg::Plus;
  double leg_start_t_ = 0.0;
  Vector x_start_, eta_plus_, eta_minus_, eta_sum_;
  Vector centre_;                    // x where the test motions started
  Vector sigma_;                     // σ̂ of η per frame (note_noise)
  Vector eta_last_;                  // the hold's last sample
  Vector noise_plus_, noise_minus_;  // held_noise() of the two ends
  int fresh_held_ = 0;               // distinct samples (camera frames) in the hold
  Matrix change_, basis_;            // η(+) − η(−) of each axis; judge_columns()' orthonormal basis
  Vector column_noise_, residual_;   // the noise of each change (0: none, or not measured); scratch
  bool provisional_ = false;
  double weakest_snr_ = std::numeric_limits<double>::infinity();
  Vector periods_, eta_ref_;  // eta_ref_: the hold's first sample, which an angle is summed about
  double x_plus_ = 0.0, x_minus_ = 0.0, x_sum_ = 0.0;
  int held_ = 0;  // cycles summed in eta_sum_
};

}  // namespace softservo::estimators
