#include "run/convergence_judge.hpp"

#include <algorithm>
#include <cmath>

namespace softservo::host {

namespace {
// W cycles of δt cover `settle`: the classic rule counted δt per in-band
// cycle until the sum reached settle (to 1e-12).
int window_cycles(double settle, double dt) {
  return std::max(1, static_cast<int>(std::ceil((settle - 1e-12) / dt - 1e-9)));
}
}  // namespace

ConvergenceJudge::ConvergenceJudge(const Vector& tolerance, double settle, double dt)
    : tol_(tolerance), dt_(dt), w_(window_cycles(settle, dt)) {
  const auto m = tolerance.size();
  samples_ = Matrix::Zero(m, w_);
  fresh_.assign(static_cast<std::size_t>(w_), 0);
  t_.assign(static_cast<std::size_t>(w_), 0.0);
  sum_ = mean_ = noise_ = d2_ = prev_ = last_ = Vector::Zero(m);
}

void ConvergenceJudge::restart() {
  head_ = count_ = 0;
  sum_.setZero();
}

bool ConvergenceJudge::add(double t, VectorCRef err, bool fresh) {
  ++added_;
  if (count_ == w_)
    sum_ -= samples_.col(head_);  // the oldest sample leaves a full window
  else
    ++count_;
  samples_.col(head_) = err;
  fresh_[static_cast<std::size_t>(head_)] = fresh ? 1 : 0;
  t_[static_cast<std::size_t>(head_)] = t;
  sum_ += err;
  head_ = (head_ + 1) % w_;
  if (count_ < w_) return false;
  t_start_ = t_[static_cast<std::size_t>(slot(0))];
  // The running mean decides cheaply whether the exact pass is worth it.
  if (((sum_ / static_cast<double>(w_)).cwiseAbs().array() >= tol_.array() * (1.0 + 1e-9)).any()) return false;
  return judge_exactly();
}

// σ² = mean((e_k − 2e_{k−1} + e_{k−2})²) / 6 over consecutive fresh samples
// of the window (all three inside it: an entry into the band is not noise).
void ConvergenceJudge::measure_noise() const {
  if (measured_at_ == added_ || count_ < w_) return;
  measured_at_ = added_;
  d2_.setZero();
  int seen = 0;
  long terms = 0;
  for (int k = 0; k < w_; ++k) {
    const int j = slot(k);
    if (!fresh_[static_cast<std::size_t>(j)]) continue;
    const auto e = samples_.col(j);
    if (seen >= 2) {
      d2_.array() += (e - 2.0 * last_ + prev_).array().square();
      ++terms;
    }
    prev_ = last_;
    last_ = e;
    ++seen;
  }
  if (terms == 0) return;
  noise_ = (d2_ / (6.0 * static_cast<double>(terms))).cwiseSqrt();
  noise_known_ = true;
}

bool ConvergenceJudge::noise_known() const {
  measure_noise();
  return noise_known_;
}

const Vector& ConvergenceJudge::noise() const {
  measure_noise();
  return noise_;
}

// (a) and (b) recomputed from the samples themselves (the running sum only
// filtered): no rounding drift decides convergence.
bool ConvergenceJudge::judge_exactly() {
  measure_noise();
  mean_.setZero();
  for (int k = 0; k < w_; ++k) {
    const auto e = samples_.col(k);
    mean_ += e;
    if ((e.cwiseAbs().array() >= tol_.array() + 4.0 * noise_.array()).any()) return false;
  }
  mean_ /= static_cast<double>(w_);
  return (mean_.cwiseAbs().array() < tol_.array()).all();
}

}  // namespace softservo::host
