// A small, sound Broyden estimator (eq. 9) for the estimator bites: each
// broken plugin switches on exactly one defect, so conformance can show that
// its own check — and no other — catches it.
//   PoisonableFilter: δη and δx pass a low-pass filter whose state a single
//                     NaN or Inf turns non-finite for good; every update is
//                     then skipped (Â finite, but it never learns again).
//   EndlessExploring: exploring() never returns false.
#pragma once

#include <softservo/plugin.hpp>

#include <cmath>

namespace softservo::testing {

enum class BroydenDefect { PoisonableFilter, EndlessExploring };

template <BroydenDefect Defect>
class TestBroyden final : public Estimator {
 public:
  explicit TestBroyden(const Context& ctx)
      : m_(ctx.task_dim),
        n_(ctx.robot_coordinates()),
        A_(Matrix::Identity(m_, n_)),
        deta_f_(Vector::Zero(m_)),
        dx_f_(Vector::Zero(n_)),
        innovation_(Vector::Zero(m_)) {
    if (m_ < 1) throw ConfigError("", "needs the task dimension");
  }
  void reset(VectorCRef, VectorCRef) override {
    A_.setIdentity();
    deta_f_.setZero();
    dx_f_.setZero();
    t_ = 0.0;
  }
  void update(const EstimatorInput& in) override {
    t_ = in.t;
    if (Defect == BroydenDefect::PoisonableFilter) {
      // The defect: the input is filtered before it is looked at.
      deta_f_ = kKeep * deta_f_ + (1 - kKeep) * in.deta;
      dx_f_ = kKeep * dx_f_ + (1 - kKeep) * in.dx;
    } else {
      if (!in.deta.allFinite() || !in.dx.allFinite()) return;
      deta_f_ = kKeep * deta_f_ + (1 - kKeep) * in.deta;
      dx_f_ = kKeep * dx_f_ + (1 - kKeep) * in.dx;
    }
    if (!deta_f_.allFinite() || !dx_f_.allFinite()) return;
    const double n2 = dx_f_.squaredNorm();
    if (!(n2 > kMinStep * kMinStep) || !std::isfinite(n2)) return;
    // No temporaries: [loop] calls must not allocate.
    innovation_ = deta_f_;
    innovation_.noalias() -= A_ * dx_f_;
    const double size = innovation_.norm() / std::sqrt(n2);
    if (!std::isfinite(size)) return;
    innovation_ *= kGain / n2;
    if (size > kMaxJump) innovation_ *= kMaxJump / size;  // one outlier cannot throw Â far off
    A_.noalias() += innovation_ * dx_f_.transpose();
  }
  const Matrix& jacobian() const override { return A_; }
  bool exploring(VectorRef u) override {
    if (Defect != BroydenDefect::EndlessExploring) return false;
    for (int i = 0; i < n_; ++i) u(i) = 0.002 * std::cos(2 * M_PI * 0.2 * (1 + 0.5 * i) * t_);
    return true;  // the defect: never hands over
  }

 private:
  static constexpr double kGain = 0.05, kKeep = 0.5, kMinStep = 1e-5, kMaxJump = 20.0;
  int m_, n_;  // feature values, robot coordinates: Â is m × n
  Matrix A_;
  Vector deta_f_, dx_f_, innovation_;
  double t_ = 0.0;
};

}  // namespace softservo::testing
