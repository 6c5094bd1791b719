// Newton / modified-Newton quasi-static solver with a reused symbolic factorisation.
#include "sim/solver.hpp"

#include <Eigen/OrderingMethods>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace softservo::sim {

namespace {

// What the solver needs of an element type: its node count, and its energy,
// gradient and tangent from the current node positions. The assembly
// (pattern, scatter, residual) is the same code for every element.
template <class Rest>
struct ElementKernel;

template <>
struct ElementKernel<TetRest> {
  static constexpr int kNodes = 4;
  static bool forces(const Lame& m, const TetRest& t, const std::array<Eigen::Vector3d, 4>& x,
                     Eigen::Matrix<double, 3, 4>& f, Eigen::Matrix<double, 12, 12>* K) {
    return neo_hookean_element(m, t, deformation_gradient(t, x), f, K);
  }
  static double energy(const Lame& m, const TetRest& t, const std::array<Eigen::Vector3d, 4>& x) {
    return neo_hookean_energy(m, t, deformation_gradient(t, x));
  }
};

template <>
struct ElementKernel<Tet10Rest> {
  static constexpr int kNodes = 10;
  static bool forces(const Lame& m, const Tet10Rest& t, const std::array<Eigen::Vector3d, 10>& x,
                     Eigen::Matrix<double, 3, 10>& f, Eigen::Matrix<double, 30, 30>* K) {
    return tet10_element(m, t, x, f, K);
  }
  static double energy(const Lame& m, const Tet10Rest& t, const std::array<Eigen::Vector3d, 10>& x) {
    return tet10_energy(m, t, x);
  }
};

template <std::size_t N>
inline void gather(const Eigen::VectorXd& x, const std::array<int, N>& n, std::array<Eigen::Vector3d, N>& out) {
  for (std::size_t a = 0; a < N; ++a) out[a] = x.segment<3>(3 * n[a]);
}

// solve(): how many poor steps in a row a change of the contact set excuses
// from the refresh of the tangent.
constexpr int kMaxExcused = 2;

}  // namespace

QuasiStaticSolver::QuasiStaticSolver(std::vector<TetRest> tets, Lame material, int node_count,
                                     const std::vector<char>& constrained, SolverOptions options, double force_scale)
    : tets_(std::move(tets)),
      material_(material),
      node_count_(node_count),
      options_(options),
      force_scale_(force_scale) {
  setup(tets_, constrained);
}

QuasiStaticSolver::QuasiStaticSolver(std::vector<Tet10Rest> tets, Lame material, int node_count,
                                     const std::vector<char>& constrained, SolverOptions options, double force_scale)
    : tets10_(std::move(tets)),
      material_(material),
      node_count_(node_count),
      options_(options),
      force_scale_(force_scale) {
  setup(tets10_, constrained);
}

template <class Rest>
void QuasiStaticSolver::setup(const std::vector<Rest>& elements, const std::vector<char>& constrained) {
  if (static_cast<int>(constrained.size()) != node_count_) throw std::invalid_argument("constraint flags: wrong size");
  number_free_dofs(constrained);
  order_unknowns(elements);
  K_ = tangent_pattern(elements, true);
  std::fill(K_.valuePtr(), K_.valuePtr() + K_.nonZeros(), 0.0);
  map_element_slots(elements);
  factor_.analyzePattern(K_);
  if (factor_.info() != Eigen::Success) throw std::invalid_argument("tangent pattern analysis failed");
  // A first numeric factorisation sizes D (Eigen allocates it there, not in
  // analyzePattern): of the zero matrix, which fails, but not in the loop.
  factor_.factorize_in_place(K_);
  // Upper triangle, sorted rows: each column's last entry is its diagonal
  // (always present: a free dof couples with itself).
  diagonal_slots_.resize(static_cast<std::size_t>(n_free_));
  for (int c = 0; c < n_free_; ++c) diagonal_slots_[c] = K_.outerIndexPtr()[c + 1] - 1;
  K_values_.setZero(K_.nonZeros());
  index_node_elements(elements);
  size_work_buffers(elements.size(), 3 * ElementKernel<Rest>::kNodes);
}

void QuasiStaticSolver::number_free_dofs(const std::vector<char>& constrained) {
  // Natural numbering of the free dofs (order_unknowns permutes it).
  dof_.assign(3 * static_cast<std::size_t>(node_count_), -1);
  for (int k = 0; k < node_count_; ++k)
    if (!constrained[k])
      for (int i = 0; i < 3; ++i) dof_[3 * k + i] = n_free_++;
  if (n_free_ == 0) throw std::invalid_argument("the body has no free node");
}

template <class Rest>
QuasiStaticSolver::SpMat QuasiStaticSolver::tangent_pattern(const std::vector<Rest>& elements, bool upper_only) const {
  constexpr int n = ElementKernel<Rest>::kNodes, m = 3 * n;
  std::vector<Eigen::Triplet<double, int>> trip;
  trip.reserve(elements.size() * m * m);
  for (const auto& t : elements)
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) {
            const int r = dof_[3 * t.nodes[a] + i], c = dof_[3 * t.nodes[b] + j];
            if (r < 0 || c < 0 || (upper_only && r > c)) continue;
            trip.emplace_back(r, c, 1.0);
          }
  SpMat A(n_free_, n_free_);
  A.setFromTriplets(trip.begin(), trip.end());
  A.makeCompressed();
  return A;
}

template <class Rest>
void QuasiStaticSolver::order_unknowns(const std::vector<Rest>& elements) {
  // A fill-reducing ordering (AMD), applied once to the numbering so that
  // the factorisation itself needs no permutation (and no copy).
  const SpMat full = tangent_pattern(elements, false);
  Eigen::AMDOrdering<int> amd;
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> pinv;
  amd(full, pinv);
  if (pinv.size() != n_free_) return;
  const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> p = pinv.inverse();
  for (auto& d : dof_)
    if (d >= 0) d = p.indices()[d];
}

template <class Rest>
void QuasiStaticSolver::map_element_slots(const std::vector<Rest>& elements) {
  // Where each element stiffness entry lands in K_.
  constexpr int n = ElementKernel<Rest>::kNodes, m = 3 * n;
  slots_.assign(elements.size() * m * m, -1);
  for (std::size_t e = 0; e < elements.size(); ++e) {
    const auto& t = elements[e];
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) {
            const int r = dof_[3 * t.nodes[a] + i], c = dof_[3 * t.nodes[b] + j];
            if (r < 0 || c < 0 || r > c) continue;
            const int* begin = K_.innerIndexPtr() + K_.outerIndexPtr()[c];
            const int* end = K_.innerIndexPtr() + K_.outerIndexPtr()[c + 1];
            const int* it = std::lower_bound(begin, end, r);
            slots_[e * m * m + (3 * a + i) * m + (3 * b + j)] = static_cast<int>(it - K_.innerIndexPtr());
          }
  }
}

template <class Rest>
void QuasiStaticSolver::index_node_elements(const std::vector<Rest>& elements) {
  // Which elements use each node (kept_gradient re-evaluates those of the nodes that moved).
  constexpr int n = ElementKernel<Rest>::kNodes;
  node_elements_start_.assign(static_cast<std::size_t>(node_count_) + 1, 0);
  for (const auto& t : elements)
    for (int a = 0; a < n; ++a) ++node_elements_start_[static_cast<std::size_t>(t.nodes[a]) + 1];
  for (int k = 0; k < node_count_; ++k) node_elements_start_[k + 1] += node_elements_start_[k];
  node_elements_.resize(static_cast<std::size_t>(node_elements_start_.back()));
  std::vector<int> fill(node_elements_start_.begin(), node_elements_start_.end() - 1);
  for (std::size_t e = 0; e < elements.size(); ++e)
    for (int a = 0; a < n; ++a) node_elements_[fill[elements[e].nodes[a]]++] = static_cast<int>(e);
}

void QuasiStaticSolver::size_work_buffers(std::size_t element_count, int element_dofs) {
  element_forces_.assign(element_count * static_cast<std::size_t>(element_dofs), 0.0);
  element_marked_.assign(element_count, 0);
  moved_elements_.reserve(element_count);
  gradient_x_.setZero(3 * node_count_);
  grad_.setZero(3 * node_count_);
  r_.setZero(n_free_);
  r_trial_.setZero(n_free_);
  dx_.setZero(n_free_);
  x_trial_.setZero(3 * node_count_);
}

template <class Rest>
bool QuasiStaticSolver::gradient_of(const std::vector<Rest>& elements, const Eigen::VectorXd& x,
                                    Eigen::VectorXd& out) const {
  constexpr int n = ElementKernel<Rest>::kNodes;
  out.setZero();
  std::array<Eigen::Vector3d, n> xe;
  Eigen::Matrix<double, 3, n> f;
  for (const auto& t : elements) {
    gather(x, t.nodes, xe);
    if (!ElementKernel<Rest>::forces(material_, t, xe, f, nullptr)) return false;
    for (int a = 0; a < n; ++a) out.template segment<3>(3 * t.nodes[a]) += f.col(a);
  }
  return true;
}

template <class Rest>
bool QuasiStaticSolver::kept_gradient_of(const std::vector<Rest>& elements, const Eigen::VectorXd& x) {
  constexpr int n = ElementKernel<Rest>::kNodes, m = 3 * n;
  // The elements around the nodes that moved; all of them once half the body has.
  moved_elements_.clear();
  const std::size_t all = elements.size();
  bool full = !gradient_valid_;
  for (int k = 0; k < node_count_ && !full; ++k) {
    if (x.segment<3>(3 * k) == gradient_x_.segment<3>(3 * k)) continue;
    for (int i = node_elements_start_[k]; i < node_elements_start_[k + 1]; ++i)
      if (const int e = node_elements_[i]; !element_marked_[e]) {
        element_marked_[e] = 1;
        moved_elements_.push_back(e);
      }
    full = 2 * moved_elements_.size() > all;
  }
  for (int e : moved_elements_) element_marked_[e] = 0;
  gradient_valid_ = false;  // until this evaluation succeeds
  std::array<Eigen::Vector3d, n> xe;
  Eigen::Matrix<double, 3, n> f;
  if (full) {  // as gradient_of, keeping each element's share
    grad_.setZero();
    for (std::size_t e = 0; e < all; ++e) {
      const auto& t = elements[e];
      gather(x, t.nodes, xe);
      if (!ElementKernel<Rest>::forces(material_, t, xe, f, nullptr)) return false;
      Eigen::Map<Eigen::Matrix<double, 3, n>> kept(&element_forces_[e * m]);
      kept = f;
      for (int a = 0; a < n; ++a) grad_.template segment<3>(3 * t.nodes[a]) += f.col(a);
    }
  } else {  // replace the shares of the elements that moved
    for (int e : moved_elements_) {
      const auto& t = elements[static_cast<std::size_t>(e)];
      gather(x, t.nodes, xe);
      if (!ElementKernel<Rest>::forces(material_, t, xe, f, nullptr)) return false;
      Eigen::Map<Eigen::Matrix<double, 3, n>> kept(&element_forces_[static_cast<std::size_t>(e) * m]);
      for (int a = 0; a < n; ++a) grad_.template segment<3>(3 * t.nodes[a]) += f.col(a) - kept.col(a);
      kept = f;
    }
  }
  gradient_x_ = x;
  gradient_valid_ = true;
  return true;
}

bool QuasiStaticSolver::kept_gradient(const Eigen::VectorXd& x) {
  return tets10_.empty() ? kept_gradient_of(tets_, x) : kept_gradient_of(tets10_, x);
}

template <class Rest>
double QuasiStaticSolver::energy_of(const std::vector<Rest>& elements, const Eigen::VectorXd& x) const {
  double w = 0.0;
  std::array<Eigen::Vector3d, ElementKernel<Rest>::kNodes> xe;
  for (const auto& t : elements) {
    gather(x, t.nodes, xe);
    w += ElementKernel<Rest>::energy(material_, t, xe);
  }
  return w;
}

template <class Rest>
bool QuasiStaticSolver::assemble(const std::vector<Rest>& elements, const Eigen::VectorXd& x, SpMat& K) const {
  constexpr int n = ElementKernel<Rest>::kNodes, m = 3 * n;
  double* v = K.valuePtr();
  std::fill(v, v + K.nonZeros(), 0.0);
  std::array<Eigen::Vector3d, n> xe;
  Eigen::Matrix<double, 3, n> f;
  Eigen::Matrix<double, m, m> Ke;
  for (std::size_t e = 0; e < elements.size(); ++e) {
    const auto& t = elements[e];
    gather(x, t.nodes, xe);
    if (!ElementKernel<Rest>::forces(material_, t, xe, f, &Ke)) return false;
    const int* s = &slots_[e * m * m];
    for (int p = 0; p < m; ++p)
      for (int q = 0; q < m; ++q)
        if (const int k = s[p * m + q]; k >= 0) v[k] += Ke(p, q);
  }
  return true;
}

bool QuasiStaticSolver::energy_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& out) const {
  const bool ok = tets10_.empty() ? gradient_of(tets_, x, out) : gradient_of(tets10_, x, out);
  if (ok && contact_) contact_->add_gradient(x, out);
  return ok;
}

double QuasiStaticSolver::energy(const Eigen::VectorXd& x) const {
  const double w = tets10_.empty() ? energy_of(tets_, x) : energy_of(tets10_, x);
  return contact_ ? w + contact_->energy(x) : w;
}

double QuasiStaticSolver::residual(const Eigen::VectorXd& x, const Eigen::VectorXd& f_ext, Eigen::VectorXd& r) {
  if (!kept_gradient(x)) return std::numeric_limits<double>::infinity();
  double m = 0.0;
  for (int g = 0; g < 3 * node_count_; ++g) {
    const int d = dof_[g];
    if (d < 0) continue;
    r[d] = grad_[g] - f_ext[g];
    // The kept gradient is the elements' only; the table's push is added per
    // node (it changes with every iterate, and costs nothing to evaluate).
    if (contact_ && g % 3 == 2) r[d] += contact_->z_gradient(x[g]);
    m = std::max(m, std::abs(r[d]));
  }
  return std::isfinite(m) ? m : std::numeric_limits<double>::infinity();
}

void QuasiStaticSolver::set_contact(const TableContact* contact) {
  contact_ = contact;
  tangent_valid_ = false;
  contact_update_.reserve(contact ? n_free_ : 0, contact ? options_.contact_rank : 0);
  active_.assign(contact ? static_cast<std::size_t>(n_free_) : 0, 0);
}

bool QuasiStaticSolver::assemble_tangent(const Eigen::VectorXd& x, SpMat& K) const {
  if (!(tets10_.empty() ? assemble(tets_, x, K) : assemble(tets10_, x, K))) return false;
  if (contact_) contact_->add_tangent(x, dof_, diagonal_slots_, K.valuePtr());
  return true;
}

void QuasiStaticSolver::restart_contact_correction(double k) {
  factor_spring_ = k;
  contact_update_.refactored(factor_spring_, active_);
}

bool QuasiStaticSolver::factorize(const Eigen::VectorXd& x) {
  if (!assemble_tangent(x, K_)) return false;
  ldlt_->factorize_in_place(K_);
  ++factorizations_total_;
  tangent_valid_ = ldlt_->info() == Eigen::Success;
  if (tangent_valid_ && corrects_contact()) {  // the correction starts again from this active set
    contact_->mark_active(x, dof_, active_);
    restart_contact_correction(contact_->spring());
  }
  return tangent_valid_;
}

bool QuasiStaticSolver::follow_contact(const Eigen::VectorXd& x) {
  if (contact_->spring() != factor_spring_) return false;  // every contact diagonal is off: refactorise
  contact_->mark_active(x, dof_, active_);
  return contact_update_.update(active_, *ldlt_);
}

void QuasiStaticSolver::newton_direction() {
  dx_ = ldlt_->solve(r_);
  if (corrects_contact()) contact_update_.correct(dx_);
  dx_ = -dx_;
}

bool QuasiStaticSolver::refresh_tangent(const Eigen::VectorXd& x, SolveStats& st) {
  // A fresh tangent at x and the Newton direction through it; false (with
  // the failure noted) if it cannot be factorised.
  if (!factorize(x)) {
    st.failure = "the tangent could not be factorised";
    return false;
  }
  ++st.factorizations;
  excused_ = 0;
  newton_direction();
  return true;
}

bool QuasiStaticSolver::wants_refresh(const Eigen::VectorXd& x) {
  if (options_.tangent == Tangent::Always || !tangent_valid_) return true;
  bool contact_moved = false;  // the active set at x differs from the one at the last iterate
  if (corrects_contact()) {
    if (!follow_contact(x)) return true;
    contact_moved = contact_update_.changed();
  }
  if (last_ratio_ <= options_.refresh_ratio) return false;
  // A step that contracted badly asks for a fresh tangent, unless nodes
  // touched or left the table in it: a kink of the penalty that no tangent
  // foresees, which the corrected one now includes. A few such steps in a
  // row: the elastic part is stale too.
  if (contact_moved && excused_ < kMaxExcused) {
    ++excused_;
    return false;
  }
  return true;
}

bool QuasiStaticSolver::line_search(Eigen::VectorXd& x, const Eigen::VectorXd& f_ext, double& rnorm, bool fresh,
                                    SolveStats& st, bool& failed) {
  // Backtracking from the full step while the residual does not decrease;
  // a direction through a stale tangent is first retried through a fresh one.
  double alpha = 1.0;
  for (int ls = 0; ls < 30; ++ls) {
    x_trial_ = x;
    for (int g = 0; g < 3 * node_count_; ++g)
      if (const int d = dof_[g]; d >= 0) x_trial_[g] += alpha * dx_[d];
    const double trial = residual(x_trial_, f_ext, r_trial_);
    if (trial < rnorm) {
      last_ratio_ = trial / rnorm;
      x.swap(x_trial_);
      r_.swap(r_trial_);
      rnorm = trial;
      return true;
    }
    if (!fresh) {
      if (!refresh_tangent(x, st)) {
        failed = true;
        return false;
      }
      fresh = true;
      alpha = 1.0;
      continue;
    }
    alpha *= 0.5;
  }
  return false;
}

SolveStats QuasiStaticSolver::solve(Eigen::VectorXd& x, const Eigen::VectorXd& f_ext) {
  SolveStats st;
  const double tol = absolute_tolerance();
  double rnorm = residual(x, f_ext, r_);
  st.residual = rnorm;
  if (!std::isfinite(rnorm)) {
    st.failure = "an element is inverted at the start of the step";
    return st;
  }
  for (int it = 0; it < options_.max_iterations; ++it) {
    if (rnorm <= tol) break;
    const bool refresh = wants_refresh(x);
    if (refresh && !refresh_tangent(x, st)) return st;
    if (!refresh) newton_direction();
    bool failed = false;
    if (!line_search(x, f_ext, rnorm, refresh, st, failed)) {
      if (!failed) st.failure = "the line search found no smaller residual";
      break;
    }
    if (last_ratio_ <= options_.refresh_ratio) excused_ = 0;
    ++st.iterations;
    st.residual = rnorm;
  }
  st.conclude(rnorm, tol);
  return st;
}

}  // namespace softservo::sim
