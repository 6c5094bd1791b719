// softservo/controller.hpp — the velocity control law u(Δη, Â) (the paper's
// eqs. 10–17), with its internal state p (eq. 11) and energy H (eq. 13).
#pragma once

#include "softservo/component.hpp"

namespace softservo {

// m feature values, n robot coordinates, m ≥ n (Context::task_dim,
// Context::robot_dim). At m = n every law is the paper's; at m > n Â has
// full column rank at best and a law works in the least-squares sense
// (docs/methods.md, "More feature values than robot axes").
struct ControlInput {
  double t;             // loop time, s
  double dt;            // period, s (integrate internal state with it)
  VectorCRef error;     // Δη = η − η*, R^m
  VectorCRef eta;       // η, R^m
  VectorCRef x;         // x, R^n (model-based laws may use it)
  MatrixCRef jacobian;  // Â, m × n, from the estimator
  // ∂η/∂s stacked over the features, m × 2k (see EstimatorInput); 0 × 0
  // when the caller has none. Since API minor 1.
  MatrixCRef feature_jacobian = empty_matrix();
};

// Written by update(); preallocated by the host: u to n, p to m.
struct ControlOutput {
  Vector u;                    // commanded robot velocity ẋ, R^n
  Vector p;                    // internal state (eq. 11), R^m; zeros for static laws
  double energy = 0.0;         // H(Δη, p) (eq. 13), or the law's own Lyapunov value
  bool near_singular = false;  // Â was inverted with damping this cycle
  explicit ControlOutput(int m = 0) : u(Vector::Zero(m)), p(Vector::Zero(m)) {}
  // m feature values, n robot coordinates. Since API minor 9.
  ControlOutput(int m, int n) : u(Vector::Zero(n)), p(Vector::Zero(m)) {}
};

class Controller : public Component {
 public:
  ~Controller() override;

  // Called once before the first cycle (and again if the run restarts) with
  // m, the task dimension; clears internal state. May allocate and throw.
  // n, the robot dimension, came with the Context (robot_coordinates()): a
  // law that cannot work with m > n throws ConfigError at construction.
  virtual void reset(int m) = 0;

  // [loop] Computes this cycle's command. Must invert Â robustly (SVD or
  // damped least squares, see linalg.hpp), never return NaN/Inf, honour its
  // own velocity limit, not allocate and not throw.
  virtual void update(const ControlInput& in, ControlOutput& out) = 0;
};

}  // namespace softservo
