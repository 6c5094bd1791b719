// sim/solver.hpp — quasi-static equilibrium of a tetrahedral body (linear
// or quadratic tetrahedra: one assembly for both) by Newton's method with a
// sparse LDLᵀ factorisation.
//
// Unknowns are the positions of the free nodes; constrained nodes (clamped or
// grasped) are given. Equilibrium: ∂W/∂x_f = f_ext,f, with W the neo-Hookean
// strain energy. Each solve starts from the positions it is handed (the last
// equilibrium: a warm start) and iterates
//     K(x) Δx = −r(x),   x ← x + α Δx
// with a backtracking step α that keeps every element uninverted and the
// residual decreasing.
//
// Cost control: the sparsity pattern, a fill-reducing ordering (AMD, applied
// to the unknowns once) and the symbolic factorisation are computed at
// construction. With Tangent::Adaptive the numeric factorisation is reused
// across iterations and steps while it still contracts the residual quickly
// (modified Newton) and refreshed when it does not; Tangent::Always is plain
// Newton. With a table, the kept factorisation follows the contact's active
// set by a low-rank correction (sim/contact_update.hpp) instead of being
// refactorised for it. solve() does not allocate. solve_robust() is the
// slower, careful variant ElasticBody's continuation uses for the steps
// solve() cannot take.
#pragma once

#include "sim/contact.hpp"
#include "sim/contact_update.hpp"
#include "sim/material.hpp"
#include "sim/tet10.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <vector>

namespace softservo::sim {

enum class Tangent { Adaptive, Always };

struct SolverOptions {
  // Converged when max |r_i| <= tolerance · force_scale (force_scale is
  // given by the body, E·h² for cell size h: displacement error ~ tolerance·h).
  double tolerance = 1e-6;
  int max_iterations = 40;
  Tangent tangent = Tangent::Adaptive;
  // Adaptive: refactorise when the last iteration reduced the residual by
  // less than this factor.
  double refresh_ratio = 0.05;
  // Adaptive, with a table: the most free dofs whose contact state may differ
  // from the kept factorisation's before it is refactorised (the columns of
  // the low-rank correction, sim/contact_update.hpp); 0 refactorises on any
  // change the ratio test catches, as without the correction.
  int contact_rank = 64;
};

struct SolveStats {
  bool converged = false;
  int iterations = 0;      // Newton iterations of this solve
  int factorizations = 0;  // numeric factorisations of this solve
  double residual = 0.0;   // final max |r_i|, N
  // On failure, what failed (a static string, never allocated): names the
  // reason a host fault message repeats.
  const char* failure = nullptr;
  // Continuation (ElasticBody::solve): fraction of the requested step that
  // was reached in equilibrium, and the number of sub-steps taken.
  double reached = 0.0;
  int substeps = 0;

  // The end of a Newton loop (both solvers): converged when the residual is
  // within tolerance, else the failure met, or the iteration budget spent.
  void conclude(double rnorm, double tol) {
    if (rnorm <= tol) {
      converged = true;
      failure = nullptr;
    } else if (!failure) {
      failure = "Newton's method did not converge within solver.max_iterations";
    }
  }
};

// SimplicialLDLT whose numeric factorisation works in place: Eigen's
// factorize() builds a temporary (unused without a permutation), which
// allocates on every call.
class InPlaceLDLT : public Eigen::SimplicialLDLT<Eigen::SparseMatrix<double, Eigen::ColMajor, int>, Eigen::Upper,
                                                 Eigen::NaturalOrdering<int>> {
 public:
  // a: upper triangle, already in the order analysed by analyzePattern().
  void factorize_in_place(const Eigen::SparseMatrix<double, Eigen::ColMajor, int>& a) {
    this->template factorize_preordered<true>(a);
  }
  // The smallest pivot of D (vectorD() returns a copy: it allocates).
  double min_pivot() const { return this->m_diag.minCoeff(); }
};

class QuasiStaticSolver {
 public:
  // constrained: one flag per node. Throws std::invalid_argument if no node is
  // free or the tangent pattern cannot be analysed.
  QuasiStaticSolver(std::vector<TetRest> tets, Lame material, int node_count, const std::vector<char>& constrained,
                    SolverOptions options, double force_scale);
  // The same with quadratic tetrahedra (sim/tet10.hpp).
  QuasiStaticSolver(std::vector<Tet10Rest> tets, Lame material, int node_count, const std::vector<char>& constrained,
                    SolverOptions options, double force_scale);

  // [loop] Moves the free nodes of x (3N, node-major) to equilibrium under
  // f_ext (3N); constrained entries of x are left as given. On failure
  // (no convergence, inverted elements) x holds the last accepted iterate.
  SolveStats solve(Eigen::VectorXd& x, const Eigen::VectorXd& f_ext);

  // [loop] The careful variant, for steps solve() could not take: a fresh
  // tangent every iteration, made positive definite by a diagonal shift where
  // the body is unstable (buckling: the Newton step would climb the energy),
  // and a backtracking (Armijo) line search on the total potential energy
  // W − f·x, so every accepted iterate lowers it and no element inverts.
  // Slower per iteration, but it converges from much farther away. Same
  // convergence test as solve(); x holds the last accepted iterate on failure.
  SolveStats solve_robust(Eigen::VectorXd& x, const Eigen::VectorXd& f_ext);

  // ∂W/∂x at every node (3N), W including the table contact if any: at equilibrium, its entries at constrained
  // nodes minus f_ext are the forces the constraints apply to the body.
  // Returns false if an element is inverted. [loop]
  bool energy_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& out) const;

  // The elements' part of that gradient as solve() evaluates it (without the
  // table contact, which solve() adds per node): kept between calls, only the
  // elements around the nodes that moved since the last call re-evaluated
  // (equal to energy_gradient without a table, up to rounding). nullptr if
  // inverted. [loop]
  const Eigen::VectorXd* kept_energy_gradient(const Eigen::VectorXd& x) { return kept_gradient(x) ? &grad_ : nullptr; }

  // Whether x is a stable equilibrium configuration: the tangent of the free
  // dofs is positive definite (false if inverted). Refactorises; the next
  // solve() starts with a fresh tangent.
  bool is_stable(const Eigen::VectorXd& x);

  // Total strain energy W(x), plus the contact's (+inf if inverted).
  double energy(const Eigen::VectorXd& x) const;

  // Change the material (e.g. a stiffness fault); the tangent is refreshed
  // at the next solve.
  void set_material(Lame m, double force_scale) {
    material_ = m;
    force_scale_ = force_scale;
    tangent_valid_ = false;
    gradient_valid_ = false;
  }
  // Forget the factorisation (the next solve refactorises).
  void invalidate_tangent() { tangent_valid_ = false; }
  // A table plane whose penalty joins the energy, residual and tangent
  // (sim/contact.hpp), or nullptr; not owned, must outlive the solver.
  // Sizes the contact correction's buffers (allocates).
  void set_contact(const TableContact* contact);

  int free_dofs() const { return n_free_; }
  const SolverOptions& options() const { return options_; }
  double absolute_tolerance() const { return options_.tolerance * force_scale_; }
  const Lame& material() const { return material_; }
  // The elements: linear (tets) or quadratic (tets10); the other is empty.
  const std::vector<TetRest>& tets() const { return tets_; }
  const std::vector<Tet10Rest>& tets10() const { return tets10_; }
  long factorizations_total() const { return factorizations_total_; }
  // Non-zeros of the factor L (fill-in diagnostics; valid after a factorisation).
  long factor_nonzeros() const { return static_cast<long>(ldlt_->matrixL().nestedExpression().nonZeros()); }

 private:
  using SpMat = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  // Residual r = ∂W/∂x_f − f_ext,f (free dofs, permuted). Returns max |r_i|,
  // or +inf if an element is inverted.
  double residual(const Eigen::VectorXd& x, const Eigen::VectorXd& f_ext, Eigen::VectorXd& r);
  bool factorize(const Eigen::VectorXd& x);
  // The tangent at x (elements and contact) into the values of K, which has
  // K_'s pattern. False if an element is inverted.
  bool assemble_tangent(const Eigen::VectorXd& x, SpMat& K) const;
  // The contact correction starts again from the active set `active` of a
  // factorisation just made with the spring k.
  void restart_contact_correction(double k);
  // Setup, in its steps (solver.cpp).
  void number_free_dofs(const std::vector<char>& constrained);
  template <class Rest>
  SpMat tangent_pattern(const std::vector<Rest>& elements, bool upper_only) const;
  template <class Rest>
  void order_unknowns(const std::vector<Rest>& elements);
  template <class Rest>
  void map_element_slots(const std::vector<Rest>& elements);
  template <class Rest>
  void index_node_elements(const std::vector<Rest>& elements);
  void size_work_buffers(std::size_t element_count, int element_dofs);
  // solve()'s parts: whether this iteration needs a fresh tangent before its
  // direction, and the line search along dx_ (false: no smaller residual).
  bool wants_refresh(const Eigen::VectorXd& x);
  bool line_search(Eigen::VectorXd& x, const Eigen::VectorXd& f_ext, double& rnorm, bool fresh, SolveStats& st,
                   bool& failed);
  bool refresh_tangent(const Eigen::VectorXd& x, SolveStats& st);
  // Whether solve() keeps the factorisation's contact part current by the
  // low-rank correction.
  bool corrects_contact() const {
    return contact_ && options_.tangent == Tangent::Adaptive && contact_update_.capacity() > 0;
  }
  // Brings the correction to the active set at x; false if the factorisation
  // must be refreshed instead (too many changes, or a changed spring).
  bool follow_contact(const Eigen::VectorXd& x);
  // dx_ = −K⁻¹ r_ through the kept factorisation and the contact correction.
  void newton_direction();
  // Shared by both element types (solver.cpp).
  template <class Rest>
  void setup(const std::vector<Rest>& elements, const std::vector<char>& constrained);
  template <class Rest>
  bool gradient_of(const std::vector<Rest>& elements, const Eigen::VectorXd& x, Eigen::VectorXd& out) const;
  template <class Rest>
  double energy_of(const std::vector<Rest>& elements, const Eigen::VectorXd& x) const;
  // ∂W/∂x at x into grad_, re-evaluating only the elements around the nodes
  // where x differs from the last call's positions (a new step: only the
  // grasped nodes moved), else every element. Returns false if inverted.
  bool kept_gradient(const Eigen::VectorXd& x);
  template <class Rest>
  bool kept_gradient_of(const std::vector<Rest>& elements, const Eigen::VectorXd& x);
  template <class Rest>
  bool assemble(const std::vector<Rest>& elements, const Eigen::VectorXd& x, SpMat& K) const;
  // Refactorises the assembled tangent (kept in K_values_) plus shift · the
  // largest diagonal entry on the diagonal. Returns whether it is positive
  // definite.
  bool factorize_shifted(double shift);
  // Total potential energy W(x) − f_ext·x (+inf if inverted).
  double potential(const Eigen::VectorXd& x, const Eigen::VectorXd& f_ext) const;

  std::vector<TetRest> tets_;
  std::vector<Tet10Rest> tets10_;
  Lame material_;
  int node_count_;
  SolverOptions options_;
  double force_scale_;
  int n_free_ = 0;
  std::vector<int> dof_;             // 3N: global dof -> free (permuted) index, or -1
  std::vector<int> slots_;           // (3n)² per element: index into K_.valuePtr(), or -1
  std::vector<int> diagonal_slots_;  // index into K_.valuePtr() of each diagonal entry
  Eigen::VectorXd K_values_;         // the unshifted assembled tangent (robust solve)
  SpMat K_;                          // upper triangle of the free-free tangent
  InPlaceLDLT factor_;               // the kept factorisation of K_'s pattern
  InPlaceLDLT* ldlt_ = &factor_;
  bool tangent_valid_ = false;
  double last_ratio_ = 1.0;
  long factorizations_total_ = 0;
  const TableContact* contact_ = nullptr;
  ContactUpdate contact_update_;
  std::vector<char> active_;    // per free index: the contact's active set (follow_contact, factorize)
  double factor_spring_ = 0.0;  // the table's k in the kept factorisation
  int excused_ = 0;             // consecutive poor steps let pass because the contact set changed
  // Work buffers (sized once).
  Eigen::VectorXd grad_, r_, r_trial_, dx_, x_trial_;
  // kept_gradient(): grad_ is ∂W/∂x at gradient_x_ when gradient_valid_,
  // each element's share of it in element_forces_ (3n per element).
  Eigen::VectorXd gradient_x_;
  bool gradient_valid_ = false;
  std::vector<double> element_forces_;
  std::vector<int> node_elements_start_, node_elements_;  // node -> the elements using it (CSR)
  std::vector<char> element_marked_;
  std::vector<int> moved_elements_;
};

}  // namespace softservo::sim
