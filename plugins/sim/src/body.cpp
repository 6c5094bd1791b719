// The elastic object: constraints, markers, loads and the quasi-static state.
#include "sim/body.hpp"

#include "sim/rest_elements.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace softservo::sim {

std::vector<MarkerSpec> default_markers() {
  return {{Face::ZPlus, 0.20, 0.5},
          {Face::ZPlus, 0.35, 0.5},
          {Face::ZPlus, 0.50, 0.5},
          {Face::ZPlus, 0.65, 0.5},
          {Face::ZPlus, 0.80, 0.5}};
}

ElasticBody::ElasticBody(const BodyConfig& config)
    : config_(config), mesh_(config.origin, config.size, config.cells, config.element) {
  if (!(config.young_modulus > 0)) throw std::invalid_argument("Young's modulus must be positive");
  if (!(config.poisson_ratio >= 0 && config.poisson_ratio < 0.5))
    throw std::invalid_argument("Poisson's ratio must be in [0, 0.5)");
  const std::vector<int> owner = claim_regions();
  init_state();
  place_markers();
  build_elements(owner);
}

std::vector<int> ElasticBody::claim_regions() {
  const BodyConfig& config = config_;
  const int N = mesh_.node_count();
  std::vector<int> owner(static_cast<std::size_t>(N), -2);  // -2 free, -1 clamped, g grasp
  if (config.clamped) {
    clamped_nodes_ = mesh_.select(*config.clamped, config.clamp_depth);
    for (int n : clamped_nodes_) owner[n] = -1;
  }
  for (std::size_t g = 0; g < config.grasps.size(); ++g) {
    auto nodes = select_region(mesh_, config.grasps[g], config.grasp_depth);
    for (int n : nodes)
      if (owner[n] != -2)
        throw std::invalid_argument(
            std::string("grasp region ") + std::to_string(g) + " (" + grasp_region_name(config.grasps[g]) +
            ") overlaps " +
            (owner[n] == -1 ? std::string("the clamped region") : "grasp region " + std::to_string(owner[n])));
      else
        owner[n] = static_cast<int>(g);
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    Eigen::AlignedBox3d box;
    for (int n : nodes) {
      c += mesh_.rest()[n];
      box.extend(mesh_.rest()[n]);
    }
    grasp_center_.emplace_back(c / static_cast<double>(nodes.size()));
    grasp_box_.push_back(box);
    grasp_nodes_.push_back(std::move(nodes));
  }
  grasp_motion_.assign(grasp_nodes_.size(), Eigen::Isometry3d::Identity());
  solved_motion_ = target_motion_ = grasp_motion_;
  if (clamped_nodes_.empty() && grasp_nodes_.empty())
    throw std::invalid_argument("the object needs a clamped face or at least one grasp (it would float freely)");
  return owner;
}

void ElasticBody::init_state() {
  const int N = mesh_.node_count();
  rest_.resize(3 * N);
  for (int n = 0; n < N; ++n) rest_.segment<3>(3 * n) = mesh_.rest()[n];
  x_ = rest_;
  backup_ = rest_;
  prev_eq_ = rest_;
  substep_backup_ = rest_;
  work_.setZero(3 * N);
  solved_load_.setZero(3 * N);  // the rest shape is the equilibrium without loads
  step_load_.setZero(3 * N);
}

void ElasticBody::place_markers() {
  const BodyConfig& config = config_;
  // Markers: find the boundary quad of the face that contains (a, b), then
  // the triangle of its diagonal split (0-1-2 / 0-2-3) and the weights.
  for (std::size_t i = 0; i < config.markers.size(); ++i) {
    const auto& ms = config.markers[i];
    if (!(ms.a >= 0 && ms.a <= 1 && ms.b >= 0 && ms.b <= 1))
      throw std::invalid_argument("marker " + std::to_string(i) + ": surface coordinates must be in [0, 1]");
    const auto ax = face_plane_axes(ms.face);
    Eigen::Vector3d P = config.origin;
    P[ax[0]] += ms.a * config.size[ax[0]];
    P[ax[1]] += ms.b * config.size[ax[1]];
    const int n_ax = face_axis(ms.face);
    if (face_is_max(ms.face)) P[n_ax] += config.size[n_ax];
    bool found = false;
    for (const auto& q : mesh_.boundary()) {
      if (q.face != ms.face) continue;
      const std::array<std::array<int, 3>, 2> tris{
          {{q.nodes[0], q.nodes[1], q.nodes[2]}, {q.nodes[0], q.nodes[2], q.nodes[3]}}};
      for (const auto& tri : tris) {
        // 2-D barycentric coordinates in the face plane.
        Eigen::Vector2d p(P[ax[0]], P[ax[1]]), v[3];
        for (int k = 0; k < 3; ++k) v[k] = Eigen::Vector2d(mesh_.rest()[tri[k]][ax[0]], mesh_.rest()[tri[k]][ax[1]]);
        Eigen::Matrix2d M;
        M << v[1] - v[0], v[2] - v[0];
        const Eigen::Vector2d l = M.inverse() * (p - v[0]);
        const Eigen::Vector3d w(1.0 - l.sum(), l[0], l[1]);
        if (w.minCoeff() >= -1e-12) {
          markers_.push_back(surface_point(ms.face, tri, w, P));
          found = true;
          break;
        }
      }
      if (found) break;
    }
    if (!found) throw std::invalid_argument("marker " + std::to_string(i) + " is not on its face");
  }
}

void ElasticBody::build_elements(const std::vector<int>& owner) {
  const BodyConfig& config = config_;
  const int N = mesh_.node_count();
  // Elements, gravity as consistent nodal loads (linear tets: a quarter of
  // each tet's weight per node; quadratic: tet10_load_shares()).
  std::vector<TetRest> tets;
  std::vector<Tet10Rest> tets10;
  gravity_.setZero(3 * N);
  if (config.element == ElementType::Tet4) {
    tets = rest_elements<TetRest>(mesh_, mesh_.tets());
    for (const auto& e : tets) {
      const Eigen::Vector3d w = config.density * e.volume * config.gravity / 4.0;
      for (int a = 0; a < 4; ++a) gravity_.segment<3>(3 * e.nodes[a]) += w;
    }
  } else {
    tets10 = rest_elements<Tet10Rest>(mesh_, mesh_.tets10());
    for (const auto& e : tets10) {
      const Eigen::Vector3d w = config.density * e.volume * config.gravity;
      for (int a = 0; a < 10; ++a) gravity_.segment<3>(3 * e.nodes[a]) += tet10_load_shares()[a] * w;
    }
  }
  load_ = gravity_;

  std::vector<char> constrained(static_cast<std::size_t>(N), 0);
  for (int n = 0; n < N; ++n) constrained[n] = owner[n] != -2;
  constrained_ = constrained;
  const double h = mesh_.min_cell_size();
  const Lame lame = Lame::from_young_poisson(config.young_modulus, config.poisson_ratio);
  const double force_scale = config.young_modulus * h * h;
  if (config.element == ElementType::Tet4)
    solver_ = std::make_unique<QuasiStaticSolver>(std::move(tets), lame, N, constrained, config.solver, force_scale);
  else
    solver_ = std::make_unique<QuasiStaticSolver>(std::move(tets10), lame, N, constrained, config.solver, force_scale);
  if (config.table.enabled) {
    if (!(config.table.stiffness > 0)) throw std::invalid_argument("the table's stiffness must be positive");
    table_ = std::make_unique<TableContact>(config.table.height, config.table.stiffness * config.young_modulus * h);
    solver_->set_contact(table_.get());
  }
}

void ElasticBody::copy_state_from(const ElasticBody& other) {
  x_ = other.x_;
  prev_eq_ = other.x_;  // no secant prediction from a copied state
  solved_load_ = other.solved_load_;
  for (std::size_t g = 0; g < grasp_motion_.size(); ++g) {
    grasp_motion_[g] = other.grasp_motion_[g];
    solved_motion_[g] = other.solved_motion_[g];
  }
}

void ElasticBody::reset() {
  x_ = rest_;
  prev_eq_ = rest_;
  solved_load_.setZero();
  for (auto& T : grasp_motion_) T.setIdentity();
  solved_motion_ = grasp_motion_;
  solver_->invalidate_tangent();
}

void ElasticBody::place_constrained() {
  for (int n : clamped_nodes_) x_.segment<3>(3 * n) = rest_.segment<3>(3 * n);
  for (std::size_t g = 0; g < grasp_nodes_.size(); ++g) {
    const Eigen::Isometry3d& T = grasp_motion_[g];
    for (int n : grasp_nodes_[g]) x_.segment<3>(3 * n) = T * Eigen::Vector3d(rest_.segment<3>(3 * n));
  }
}

namespace {
Eigen::Isometry3d interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s) {
  const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = qa.slerp(s, qb).toRotationMatrix();
  T.translation() = (1 - s) * a.translation() + s * b.translation();
  return T;
}
}  // namespace

SolveStats ElasticBody::solve() {
  for (const auto& T : grasp_motion_)
    if (!T.matrix().allFinite()) {
      last_stats_ = SolveStats{};
      last_stats_.failure = "a grasp motion is not finite";
      return last_stats_;
    }
  backup_ = x_;
  place_constrained();
  // Secant predictor for the free nodes.
  double num = 0.0, den = 0.0;
  const int N = node_count();
  for (int n = 0; n < N; ++n)
    if (constrained_[static_cast<std::size_t>(n)])
      for (int i = 3 * n; i < 3 * n + 3; ++i) {
        const double now = x_[i] - backup_[i], before = backup_[i] - prev_eq_[i];
        num += now * before;
        den += before * before;
      }
  if (den > 0) {
    const double alpha = std::clamp(num / den, 0.0, 1.5);
    for (int n = 0; n < N; ++n)
      if (!constrained_[static_cast<std::size_t>(n)])
        for (int i = 3 * n; i < 3 * n + 3; ++i) x_[i] += alpha * (backup_[i] - prev_eq_[i]);
  }
  last_stats_ = solver_->solve(x_, load_);
  last_stats_.reached = last_stats_.converged ? 1.0 : 0.0;
  last_stats_.substeps = 1;
  if (!last_stats_.converged) last_stats_ = continue_from_last_equilibrium();
  if (last_stats_.converged) {
    solved_motion_ = grasp_motion_;
    solved_load_ = load_;
    prev_eq_ = backup_;
  } else {
    x_ = backup_;  // never a silent jump: the body stays at its last equilibrium
  }
  return last_stats_;
}

SolveStats ElasticBody::continue_from_last_equilibrium() {
  // Continuation in s ∈ [0, 1] from the last equilibrium (s = 0) to the
  // requested grasp motions and loads (s = 1): the step length adapts, halved
  // after a failed sub-step and doubled after an easy one, and each sub-step
  // is solved by the careful Newton (energy line search, stabilised tangent).
  // A step that still fails at the smallest sub-step is not solvable from
  // here (e.g. it would crush the body through itself): reported, not taken.
  constexpr double kMinSubstep = 1.0 / 1024;
  constexpr int kMaxSubsteps = 512;  // attempts, successful or not: bounds the time a fault takes
  for (std::size_t g = 0; g < grasp_motion_.size(); ++g) target_motion_[g] = grasp_motion_[g];
  x_ = backup_;
  substep_backup_ = backup_;
  SolveStats total;
  total.converged = false;
  double s = 0.0, ds = 0.5;
  int attempts = 0;
  while (s < 1.0 && attempts < kMaxSubsteps) {
    ++attempts;
    const double s_next = std::min(1.0, s + ds);
    for (std::size_t g = 0; g < grasp_motion_.size(); ++g)
      grasp_motion_[g] = interpolate(solved_motion_[g], target_motion_[g], s_next);
    place_constrained();
    step_load_ = solved_load_ + s_next * (load_ - solved_load_);
    const SolveStats st = solver_->solve_robust(x_, step_load_);
    total.iterations += st.iterations;
    total.factorizations += st.factorizations;
    total.residual = st.residual;
    if (st.converged) {
      s = s_next;
      ++total.substeps;
      substep_backup_ = x_;
      if (st.iterations <= 8) ds *= 2;  // an easy sub-step: try a longer one
      continue;
    }
    x_ = substep_backup_;
    total.failure = st.failure;
    ds *= 0.5;
    if (ds < kMinSubstep) break;
  }
  for (std::size_t g = 0; g < grasp_motion_.size(); ++g) grasp_motion_[g] = target_motion_[g];
  total.reached = s;
  total.converged = s >= 1.0;
  if (total.converged)
    total.failure = nullptr;
  else if (ds >= kMinSubstep)
    total.failure = "the continuation needed more than 512 sub-step attempts";
  return total;
}

void ElasticBody::set_young_modulus(double E) {
  config_.young_modulus = E;
  const double h = mesh_.min_cell_size();
  solver_->set_material(Lame::from_young_poisson(E, config_.poisson_ratio), E * h * h);
  if (table_) table_->set_spring(config_.table.stiffness * E * h);
}

void ElasticBody::set_node_load(int node, const Eigen::Vector3d& f) {
  load_.segment<3>(3 * node) = gravity_.segment<3>(3 * node) + f;
}

void ElasticBody::clear_node_loads() { load_ = gravity_; }

Eigen::Vector3d ElasticBody::grasp_force(int g) {
  // Constraint force on the body = ∂W/∂x − f_ext at the grasped nodes; the
  // gripper feels the opposite.
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  if (!solver_->energy_gradient(x_, work_)) return Eigen::Vector3d::Constant(std::nan(""));
  for (int n : grasp_nodes_[g]) f += work_.segment<3>(3 * n) - load_.segment<3>(3 * n);
  return -f;
}

Marker ElasticBody::surface_point(Face face, const std::array<int, 3>& tri, const Eigen::Vector3d& w,
                                  const Eigen::Vector3d& rest) const {
  Marker m;
  m.face = face;
  m.rest = rest;
  if (mesh_.element() == ElementType::Tet4) {
    m.count = 3;
    for (int k = 0; k < 3; ++k) {
      m.nodes[k] = tri[k];
      m.weights[k] = w[k];
    }
    return m;
  }
  // The quadratic surface triangle (corners and mid-edge nodes): the marker
  // sits on the curved surface the elements really have.
  m.count = 6;
  for (int k = 0; k < 3; ++k) {
    m.nodes[k] = tri[k];
    m.weights[k] = w[k] * (2 * w[k] - 1);
    const int l = (k + 1) % 3;
    m.nodes[3 + k] = mesh_.midedge_node(tri[k], tri[l]);
    if (m.nodes[3 + k] < 0) throw std::invalid_argument("marker triangle edge is not a mesh edge");
    m.weights[3 + k] = 4 * w[k] * w[l];
  }
  return m;
}

Eigen::Vector3d ElasticBody::marker_position(int i) const {
  const auto& m = markers_[i];
  Eigen::Vector3d p = m.weights[0] * position(m.nodes[0]);
  for (int k = 1; k < m.count; ++k) p += m.weights[k] * position(m.nodes[k]);
  return p;
}

void ElasticBody::displacement_summary(double& max_disp, double& mean_disp) const {
  max_disp = 0.0;
  double sum = 0.0;
  for (int n = 0; n < node_count(); ++n) {
    const double d = (x_.segment<3>(3 * n) - rest_.segment<3>(3 * n)).norm();
    max_disp = std::max(max_disp, d);
    sum += d;
  }
  mean_disp = sum / node_count();
}

}  // namespace softservo::sim
