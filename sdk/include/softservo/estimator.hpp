// softservo/estimator.hpp — estimates the deformation Jacobian Â ≈ ∂η/∂x
// (the paper's eq. 4), online (Broyden, eq. 9) or from a model.
#pragma once

#include "softservo/component.hpp"

namespace softservo {

// m feature values, n robot coordinates, m ≥ n (Context::task_dim,
// Context::robot_dim): Â is m × n.
//
// One cycle's observations. δη and δx are raw one-period differences
// (η(t) − η(t−δt), x(t) − x(t−δt)); filtering them is the estimator's job.
struct EstimatorInput {
  double t;         // loop time, s
  double dt;        // period, s
  VectorCRef eta;   // η(t), R^m
  VectorCRef x;     // x(t), R^n
  VectorCRef deta;  // δη(t), R^m
  VectorCRef dx;    // δx(t), R^n
  // The features' analytic Jacobian ∂η/∂s at this measurement, stacked:
  // m × 2k, each feature's rows at its η block and its columns at the
  // points it uses, zero elsewhere. With the (unknown) ∂s/∂x it gives the
  // deformation Jacobian A = (∂η/∂s)(∂s/∂x) of eq. (4). 0 × 0 when the
  // caller has none (an older host, a test harness). Since API minor 1.
  MatrixCRef feature_jacobian = empty_matrix();
  // The measured points s (2k, pixels) η was computed from. Since API minor 1.
  VectorCRef s = empty_vector();
};

class Estimator : public Component {
 public:
  ~Estimator() override;

  // Called once before the first cycle with the starting η and x. Sets Â(0)
  // (given, random, from a file, ...). May allocate and throw.
  virtual void reset(VectorCRef eta0, VectorCRef x0) = 0;

  // [loop] Updates Â from this cycle's observations. Must leave Â finite
  // whatever the input (skip the update instead). No allocation, no throw.
  virtual void update(const EstimatorInput& in) = 0;

  // [loop] The current estimate, m × n.
  virtual const Matrix& jacobian() const = 0;

  // [loop] The estimator's initialisation phase (the paper's Appendix): while
  // it returns true, the host commands `u` (written here, R^n) instead of the
  // control law's output — e.g. slow motion v_slow, or test motions along
  // each of the n axes. Returns false once Â is good enough, and for estimators that
  // need no initialisation.
  virtual bool exploring(VectorRef /*u*/) { return false; }
};

// An optional second interface of an estimator (since API minor
// SOFTSERVO_API_MINOR_RELEARN, version.hpp): the host's progress monitor
// asks it to learn Â again when the commanded motion stops reducing the
// error as Â predicts (docs/user-guide.md, "Progress"). The host reaches it
// by dynamic_cast, as Identifiable; an estimator without it — every plugin
// built before that minor — is never asked, and the monitor lowers the gain
// instead.
//
//   class MyEstimator final : public softservo::Estimator, public softservo::Relearnable { ... };
class Relearnable {
 public:
  virtual ~Relearnable();

  // [loop] Start learning Â again at the current η and x: re-run the
  // initialisation phase (test motions about x: exploring() is true again
  // and commands them), or forget what it has learned and re-estimate.
  // Returns false when it cannot (no initialisation phase configured): the
  // host then does not count it as done. No allocation, no throw.
  virtual bool relearn(VectorCRef eta, VectorCRef x) = 0;
};

}  // namespace softservo
