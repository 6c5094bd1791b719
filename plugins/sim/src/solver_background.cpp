// Background refactorisation: the next tangent's factorisation computed on
// the helper thread while the steps go on with the kept one.
//
// Determinism: the job's input is a copy of the iterate it was started at,
// its output lands in the spare factorisation and K_job_, and only the loop
// thread ever swaps it in, at a point fixed by the step count (or by the
// numbers: a stale step that failed). Whoever runs the job — the helper, or
// the loop thread in hand_over() when the helper has not started it (its
// core busy) — computes the same bits from the same input, so a run's
// results do not depend on the threads' timing, only its wall time does.
#include "sim/solver.hpp"

#include <algorithm>

namespace sim {

void QuasiStaticSolver::background_job(void* solver, int half) {
  if (half != 1) return;  // one job, not two halves: the helper takes half 1 first
  auto& s = *static_cast<QuasiStaticSolver*>(solver);
  s.job_ok_ = false;
  if (!s.assemble_tangent(s.x_job_, s.K_job_)) return;
  InPlaceLDLT& factor = *s.spare_factor();
  factor.factorize_in_place(s.K_job_);
  s.job_ok_ = factor.info() == Eigen::Success;
}

void QuasiStaticSolver::start_background(const Eigen::VectorXd& x) {
  x_job_ = x;  // sized at setup: no allocation
  if (contact_) {
    contact_->mark_active(x, dof_, active_job_);
    spring_job_ = contact_->spring();
  }
  job_superseded_ = false;
  job_posted_ = true;
  job_due_ = steps_ + options_.handover_steps;
  helper_->post(&QuasiStaticSolver::background_job, this);
}

bool QuasiStaticSolver::hand_over(SolveStats& st) {
  helper_->wait();
  job_posted_ = false;
  if (job_superseded_ || !job_ok_) {
    ++background_dropped_;
    return false;
  }
  ldlt_ = spare_factor();
  ++factorizations_total_;
  ++handovers_;
  ++st.factorizations;
  tangent_valid_ = true;
  last_ratio_ = 0.0;  // the ratio measured the tangent just replaced
  excused_ = 0;
  if (corrects_contact()) {
    std::copy(active_job_.begin(), active_job_.end(), active_.begin());
    restart_contact_correction(spring_job_);
  }
  return true;
}

void QuasiStaticSolver::drop_background() {
  if (!job_posted_) return;
  helper_->wait();
  job_posted_ = false;
  ++background_dropped_;
}

}  // namespace sim
