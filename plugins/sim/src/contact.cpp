// Frictionless table contact: the penalty energy, its gradient and tangent.
#include "sim/contact.hpp"

#include <algorithm>

namespace softservo::sim {

namespace {
// Calls f(i) for the index i of every node's z in x (3N, node-major).
template <class F>
void for_each_z(const Eigen::VectorXd& x, F f) {
  for (Eigen::Index i = 2; i < x.size(); i += 3) f(i);
}
}  // namespace

double TableContact::energy(const Eigen::VectorXd& x) const {
  double w = 0.0;
  for_each_z(x, [&](Eigen::Index i) {
    const double d = penetration(x[i]);
    w += 0.5 * k_ * d * d;
  });
  return w;
}

void TableContact::add_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) const {
  for_each_z(x, [&](Eigen::Index i) { g[i] += z_gradient(x[i]); });
}

void TableContact::add_tangent(const Eigen::VectorXd& x, const std::vector<int>& dof,
                               const std::vector<int>& diagonal_slot, double* values) const {
  for_each_z(x, [&](Eigen::Index i) {
    if (const int d = dof[static_cast<std::size_t>(i)]; d >= 0 && touching(x[i]))
      values[diagonal_slot[static_cast<std::size_t>(d)]] += k_;
  });
}

void TableContact::mark_active(const Eigen::VectorXd& x, const std::vector<int>& dof, std::vector<char>& active) const {
  std::fill(active.begin(), active.end(), 0);
  for_each_z(x, [&](Eigen::Index i) {
    if (const int d = dof[static_cast<std::size_t>(i)]; d >= 0 && touching(x[i]))
      active[static_cast<std::size_t>(d)] = 1;
  });
}

double TableContact::reaction(const Eigen::VectorXd& x) const {
  double f = 0.0;
  for_each_z(x, [&](Eigen::Index i) { f -= z_gradient(x[i]); });
  return f;
}

int TableContact::contact_count(const Eigen::VectorXd& x) const {
  int c = 0;
  for_each_z(x, [&](Eigen::Index i) { c += touching(x[i]); });
  return c;
}

double TableContact::max_penetration(const Eigen::VectorXd& x) const {
  double m = 0.0;
  for_each_z(x, [&](Eigen::Index i) { m = std::max(m, penetration(x[i])); });
  return m;
}

}  // namespace softservo::sim
