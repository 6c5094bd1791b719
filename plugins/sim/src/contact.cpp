// Frictionless table contact: the penalty energy, its gradient and tangent.
#include "sim/contact.hpp"

#include <algorithm>

namespace sim {

double TableContact::energy(const Eigen::VectorXd& x) const {
  double w = 0.0;
  for (Eigen::Index i = 2; i < x.size(); i += 3)
    if (const double d = height_ - x[i]; d > 0) w += 0.5 * k_ * d * d;
  return w;
}

void TableContact::add_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) const {
  for (Eigen::Index i = 2; i < x.size(); i += 3) g[i] += z_gradient(x[i]);
}

void TableContact::add_tangent(const Eigen::VectorXd& x, const std::vector<int>& dof,
                               const std::vector<int>& diagonal_slot, double* values) const {
  for (Eigen::Index i = 2; i < x.size(); i += 3)
    if (x[i] < height_)
      if (const int d = dof[static_cast<std::size_t>(i)]; d >= 0) values[diagonal_slot[static_cast<std::size_t>(d)]] += k_;
}

void TableContact::mark_active(const Eigen::VectorXd& x, const std::vector<int>& dof, std::vector<char>& active) const {
  std::fill(active.begin(), active.end(), 0);
  for (Eigen::Index i = 2; i < x.size(); i += 3)
    if (x[i] < height_)
      if (const int d = dof[static_cast<std::size_t>(i)]; d >= 0) active[static_cast<std::size_t>(d)] = 1;
}

double TableContact::reaction(const Eigen::VectorXd& x) const {
  double f = 0.0;
  for (Eigen::Index i = 2; i < x.size(); i += 3) f += k_ * std::max(0.0, height_ - x[i]);
  return f;
}

int TableContact::contact_count(const Eigen::VectorXd& x) const {
  int c = 0;
  for (Eigen::Index i = 2; i < x.size(); i += 3) c += x[i] < height_;
  return c;
}

double TableContact::max_penetration(const Eigen::VectorXd& x) const {
  double m = 0.0;
  for (Eigen::Index i = 2; i < x.size(); i += 3) m = std::max(m, height_ - x[i]);
  return m;
}

}  // namespace sim
