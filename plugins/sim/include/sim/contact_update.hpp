// sim/contact_update.hpp — a kept tangent factorisation corrected, exactly,
// for a change of the table contact's active set (the Woodbury identity).
//
// The table's share of the tangent is diagonal: k on the z dof of every
// penetrating free node (sim/contact.hpp). When the nodes touching the table
// change between refactorisations, the factorised K0 misses +k on the dofs
// that began to touch and holds a stale +k on those that left. With S those
// dofs, σ_s = ±1 and U = [e_s], the current tangent is
//     K = K0 + U diag(σ k) Uᵀ,
// and
//     K⁻¹ b = y − Z (diag(σ/k) + Z_S)⁻¹ y_S,   y = K0⁻¹ b,  Z = K0⁻¹ U,
// Z_S its rows at S. So a step sees the contact as a fresh tangent would, at
// the cost of one back-substitution per dof of S (each column of Z is kept
// until the next refactorisation) and a small dense |S|×|S| solve, instead
// of a numeric refactorisation (on the tet10 plates one costs as much as
// 25–45 back-substitutions, and an assembly more). The elastic part stays
// as stale as before: the solver still refactorises when the steps contract
// badly.
//
// Nothing allocates after reserve(): the columns, the capacitance matrix and
// its pivots live in buffers of the largest size, `capacity` dofs.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <vector>

namespace softservo::sim {

class ContactUpdate {
 public:
  // The factorisation the correction applies to (the solver's InPlaceLDLT is one).
  using Factor = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double, Eigen::ColMajor, int>, Eigen::Upper,
                                       Eigen::NaturalOrdering<int>>;

  // Sizes the buffers: n unknowns, at most `capacity` dofs whose contact
  // state differs from the factorised one (0: never correct). Allocates.
  void reserve(int n, int capacity);
  int capacity() const { return capacity_; }

  // The factorisation was just refreshed with the spring k on the dofs
  // flagged in `active` (one flag per unknown): nothing to correct. [loop]
  void refactored(double k, const std::vector<char>& active);

  // Brings the correction to the active set `active` (flags per unknown)
  // against `factor`, the factorisation last passed to refactored().
  // Returns false when it cannot: more than capacity() dofs differ (or have
  // differed since the refactorisation: their columns are kept), or the
  // small system is singular; the caller then refactorises. [loop]
  bool update(const std::vector<char>& active, const Factor& factor);
  // Whether the last update() found a different active set than the one
  // before it (or than the refactorisation's, if none came between).
  bool changed() const { return changed_; }
  // |S|: the dofs corrected at present.
  int rank() const { return static_cast<int>(set_.size()); }

  // y = K0⁻¹ b on entry, K⁻¹ b on return (the current active set's tangent). [loop]
  void correct(Eigen::VectorXd& y);

 private:
  // Column of Z for dof d, computing it (one back-substitution) if new.
  // -1 if the column buffer is full.
  int column(int d, const Factor& factor);
  // LU with partial pivoting of the leading m×m block of capacitance_, in
  // place (Eigen's decompositions would resize their pivot vectors).
  bool factor_capacitance(int m);

  int n_ = 0, capacity_ = 0;
  double k_ = 0.0;
  std::vector<char> factor_active_;      // the factorisation's contact flags
  std::vector<int> set_, previous_set_;  // S, sorted; and S at the update before
  std::vector<int> slot_;                // dof -> its column of Z, or -1
  std::vector<int> column_dofs_;         // the dofs whose columns were computed since refactored()
  Eigen::MatrixXd z_;                    // n × capacity: K0⁻¹ e_d per computed dof
  Eigen::MatrixXd capacitance_;          // capacity²: LU of diag(σ/k) + Z_S
  std::vector<int> pivot_;
  Eigen::VectorXd unit_, column_, rhs_;
  bool changed_ = false;
  bool valid_ = false;  // refactored() since reserve() and since the last failed update()
};

}  // namespace softservo::sim
