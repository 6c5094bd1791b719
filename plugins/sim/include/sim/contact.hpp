// sim/contact.hpp — frictionless contact of the body with a horizontal table
// plane, as a penalty term of the quasi-static potential.
//
// Every node below the plane z = height is pushed up by a linear spring:
//     W_c = Σ_n ½ k (height − z_n)²   over nodes with z_n < height,
// so the contact is part of the same energy the Newton solves minimise (its
// gradient enters the residual, its curvature k the tangent's z diagonal, its
// energy the robust solve's line search) and the active set is found by the
// Newton iterations themselves. The plane is frictionless: it pushes only
// along z. A penalty lets a node sink by f/k under a nodal force f; k is
// chosen far stiffer than the body (k = stiffness · E · h for cell size h),
// which keeps the sinking a tiny fraction of a cell.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace softservo::sim {

struct TableConfig {
  bool enabled = false;
  double height = 0.20;      // m, world z of the table's top
  double stiffness = 100.0;  // penalty k in units of E·h (Young's modulus × smallest cell edge)
};

class TableContact {
 public:
  // k: the penalty spring per node, N/m.
  TableContact(double height, double k) : height_(height), k_(k) {}

  double height() const { return height_; }
  double spring() const { return k_; }
  void set_spring(double k) { k_ = k; }

  // The one rule every member below applies: how far a node at height z is
  // below the plane (0 above it), and whether it touches (is below).
  double penetration(double z) const { return height_ - z > 0 ? height_ - z : 0.0; }
  bool touching(double z) const { return height_ - z > 0; }

  // ½ k Σ penetration² over the nodes of x (3N).
  double energy(const Eigen::VectorXd& x) const;
  // ∂W_c/∂z of one node at height z: −k · penetration.
  double z_gradient(double z) const { return -k_ * penetration(z); }
  // Adds the contact's gradient ∂W_c/∂x (the negative of the table's push) to g (3N). [loop]
  void add_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) const;
  // Adds k to the tangent's z-diagonal entries of penetrating free nodes:
  // dof maps a global dof to its free index (or −1), diagonal_slot a free
  // index to its diagonal entry in values. [loop]
  void add_tangent(const Eigen::VectorXd& x, const std::vector<int>& dof, const std::vector<int>& diagonal_slot,
                   double* values) const;
  // Flags (active, one per free index) the free dofs add_tangent raises by k,
  // clearing the others: the active set a kept factorisation is corrected
  // for (sim/contact_update.hpp). [loop]
  void mark_active(const Eigen::VectorXd& x, const std::vector<int>& dof, std::vector<char>& active) const;

  // The total force the table exerts on the body (N, along +z).
  double reaction(const Eigen::VectorXd& x) const;
  // Nodes below the plane (touching, in a penalty model).
  int contact_count(const Eigen::VectorXd& x) const;
  // The deepest penetration, m (0 if no node is below the plane).
  double max_penetration(const Eigen::VectorXd& x) const;

 private:
  double height_, k_;
};

}  // namespace softservo::sim
