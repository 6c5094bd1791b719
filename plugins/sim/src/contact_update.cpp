// The Woodbury correction of a kept factorisation for a changed contact set.
#include "sim/contact_update.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace softservo::sim {

void ContactUpdate::reserve(int n, int capacity) {
  n_ = n;
  capacity_ = std::max(0, std::min(capacity, n));
  factor_active_.assign(static_cast<std::size_t>(n), 0);
  set_.clear();
  set_.reserve(static_cast<std::size_t>(capacity_));
  previous_set_.clear();
  previous_set_.reserve(static_cast<std::size_t>(capacity_));
  column_dofs_.clear();
  column_dofs_.reserve(static_cast<std::size_t>(capacity_));
  slot_.assign(static_cast<std::size_t>(n), -1);
  z_.setZero(n, capacity_);
  capacitance_.setZero(capacity_, capacity_);
  pivot_.assign(static_cast<std::size_t>(capacity_), 0);
  unit_.setZero(n);
  column_.setZero(n);
  rhs_.setZero(capacity_);
  valid_ = false;
}

void ContactUpdate::refactored(double k, const std::vector<char>& active) {
  k_ = k;
  std::copy(active.begin(), active.begin() + n_, factor_active_.begin());
  for (int d : column_dofs_) slot_[static_cast<std::size_t>(d)] = -1;
  column_dofs_.clear();
  set_.clear();
  previous_set_.clear();
  changed_ = false;
  valid_ = true;
}

int ContactUpdate::column(int d, const Factor& factor) {
  if (const int c = slot_[static_cast<std::size_t>(d)]; c >= 0) return c;
  const int c = static_cast<int>(column_dofs_.size());
  if (c >= capacity_) return -1;
  unit_[d] = 1.0;
  column_ = factor.solve(unit_);
  unit_[d] = 0.0;
  z_.col(c) = column_;
  slot_[static_cast<std::size_t>(d)] = c;
  column_dofs_.push_back(d);
  return c;
}

bool ContactUpdate::factor_capacitance(int m) {
  Eigen::MatrixXd& a = capacitance_;
  // Every entry of diag(σ/k) + Z_S is of order 1/k (K0 holds k or more on
  // each of these diagonals); a pivot this much smaller means K is singular.
  const double tiny = 1e-13 / k_;
  for (int j = 0; j < m; ++j) {
    int p = j;
    for (int i = j + 1; i < m; ++i)
      if (std::abs(a(i, j)) > std::abs(a(p, j))) p = i;
    if (!(std::abs(a(p, j)) > tiny)) return false;
    pivot_[static_cast<std::size_t>(j)] = p;
    if (p != j)
      for (int c = 0; c < m; ++c) std::swap(a(j, c), a(p, c));
    for (int i = j + 1; i < m; ++i) a(i, j) /= a(j, j);
    for (int c = j + 1; c < m; ++c)
      for (int i = j + 1; i < m; ++i) a(i, c) -= a(i, j) * a(j, c);
  }
  return true;
}

bool ContactUpdate::update(const std::vector<char>& active, const Factor& factor) {
  if (!valid_) return false;
  previous_set_.swap(set_);  // both reserved at capacity: swapping never allocates
  set_.clear();
  for (int d = 0; d < n_; ++d)
    if (active[static_cast<std::size_t>(d)] != factor_active_[static_cast<std::size_t>(d)]) {
      if (static_cast<int>(set_.size()) == capacity_) return valid_ = false;
      set_.push_back(d);
    }
  changed_ = set_ != previous_set_;
  if (!changed_) return true;  // the capacitance factorised last time still holds
  const int m = rank();
  for (int i = 0; i < m; ++i)
    if (column(set_[static_cast<std::size_t>(i)], factor) < 0) return valid_ = false;
  for (int j = 0; j < m; ++j) {
    const int cj = slot_[static_cast<std::size_t>(set_[static_cast<std::size_t>(j)])];
    for (int i = 0; i < m; ++i) capacitance_(i, j) = z_(set_[static_cast<std::size_t>(i)], cj);
    // +k where the node touches now and did not at the refactorisation, −k where it left.
    const bool touching = active[static_cast<std::size_t>(set_[static_cast<std::size_t>(j)])] != 0;
    capacitance_(j, j) += (touching ? 1.0 : -1.0) / k_;
  }
  if (!factor_capacitance(m)) return valid_ = false;
  return true;
}

void ContactUpdate::correct(Eigen::VectorXd& y) {
  const int m = rank();
  if (m == 0) return;
  // w = (diag(σ/k) + Z_S)⁻¹ y_S by the LU factors, then y −= Z w.
  for (int i = 0; i < m; ++i) rhs_[i] = y[set_[static_cast<std::size_t>(i)]];
  for (int j = 0; j < m; ++j)
    if (const int p = pivot_[static_cast<std::size_t>(j)]; p != j) std::swap(rhs_[j], rhs_[p]);
  for (int j = 0; j < m; ++j)
    for (int i = j + 1; i < m; ++i) rhs_[i] -= capacitance_(i, j) * rhs_[j];
  for (int j = m - 1; j >= 0; --j) {
    rhs_[j] /= capacitance_(j, j);
    for (int i = 0; i < j; ++i) rhs_[i] -= capacitance_(i, j) * rhs_[j];
  }
  for (int j = 0; j < m; ++j)
    y.noalias() -= rhs_[j] * z_.col(slot_[static_cast<std::size_t>(set_[static_cast<std::size_t>(j)])]);
}

}  // namespace softservo::sim
