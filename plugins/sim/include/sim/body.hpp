// sim/body.hpp — the elastic object: a meshed block with clamped nodes,
// grasped regions moved rigidly by end effectors, surface markers, and its
// quasi-static state.
//
// Grasps are the paper's "fully constrained" contact: every node of a grasp
// region follows a rigid motion T_g (relative to the rest pose):
// x_n = T_g · X_n. Clamped nodes stay at rest. Everything else is free and
// is put in equilibrium by solve(). Purely elastic: the equilibrium depends
// only on the current grasp motions, not on the path.
#pragma once

#include "sim/contact.hpp"
#include "sim/grasp_region.hpp"
#include "sim/mesh.hpp"
#include "sim/solver.hpp"

#include <Eigen/Geometry>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace softservo::sim {

struct MarkerSpec {
  Face face = Face::ZPlus;
  double a = 0.5, b = 0.5;  // fractions [0, 1] along the face's plane axes (face_plane_axes)
};

struct BodyConfig {
  Eigen::Vector3d origin{0.40, -0.03, 0.20};  // min corner of the block at rest, m
  Eigen::Vector3d size{0.10, 0.06, 0.03};     // m
  std::array<int, 3> cells{8, 5, 3};
  // Linear tetrahedra (the default: the shipped experiments) or quadratic
  // ones (bending without locking on coarse meshes; ~7x the nodes).
  ElementType element = ElementType::Tet4;
  double young_modulus = 1e5;  // Pa
  double poisson_ratio = 0.3;
  double density = 30.0;                          // kg/m³
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};       // m/s²
  std::optional<Face> clamped = Face::XPlus;      // none: no clamped face
  double clamp_depth = 0.0;                       // m
  std::vector<GraspRegion> grasps{Face::XMinus};  // faces or edges (sim/grasp_region.hpp)
  double grasp_depth = 0.0125;                    // m
  std::vector<MarkerSpec> markers;
  // A frictionless table plane under the body (sim/contact.hpp); off by default.
  TableConfig table;
  SolverOptions solver;
};

// A marker: a point on a boundary triangle, a weighted sum of its nodes:
// the 3 corners (barycentric weights) with linear elements, the 3 corners
// and 3 mid-edge nodes (quadratic shape functions) with quadratic ones.
struct Marker {
  Face face;
  std::array<int, 6> nodes{};
  std::array<double, 6> weights{};
  int count = 3;
  Eigen::Vector3d rest;
};

class ElasticBody {
 public:
  // Throws std::invalid_argument with the reason (overlapping regions, no
  // constraint at all, marker outside its face, ...).
  explicit ElasticBody(const BodyConfig& config);

  const BodyConfig& config() const { return config_; }
  const BlockMesh& mesh() const { return mesh_; }
  int node_count() const { return mesh_.node_count(); }

  // Current node positions, 3N (node-major).
  const Eigen::VectorXd& positions() const { return x_; }
  Eigen::Vector3d position(int node) const { return x_.segment<3>(3 * node); }
  // Overwrite the whole state (e.g. to copy another body's equilibrium). The
  // size must match. Does not solve.
  void set_positions(const Eigen::VectorXd& x) { x_ = x; }
  // Copy another body's state (positions and grasp motions); both bodies
  // must come from the same configuration. No allocation.
  void copy_state_from(const ElasticBody& other);
  // Back to the rest shape, grasps at identity.
  void reset();

  int grasp_count() const { return static_cast<int>(grasp_nodes_.size()); }
  const std::vector<int>& grasp_nodes(int g) const { return grasp_nodes_[g]; }
  const std::vector<int>& clamped_nodes() const { return clamped_nodes_; }
  // Centroid of a grasp region at rest.
  const Eigen::Vector3d& grasp_center(int g) const { return grasp_center_[g]; }
  // Rest-frame bounding box of a grasp region (for drawing its gripper).
  const Eigen::AlignedBox3d& grasp_box(int g) const { return grasp_box_[g]; }
  const Eigen::Isometry3d& grasp_motion(int g) const { return grasp_motion_[g]; }
  // [loop] Sets the rigid motion of grasp g (applied at the next solve).
  void set_grasp_motion(int g, const Eigen::Isometry3d& T) { grasp_motion_[g] = T; }

  // [loop] Places the constrained nodes and solves for equilibrium. The
  // warm start is the last equilibrium plus a secant prediction: the free
  // nodes' last increment, scaled by how this step's constrained-node
  // increment projects on the last one (smooth robot motion: ~1 Newton
  // iteration per step). If the
  // jump from the last equilibrium is too large for one solve (elements
  // inverted, no convergence), it is walked by continuation: interpolated
  // rigid motions and loads in adaptive sub-steps (down to 1/1024 of the
  // step), each solved with QuasiStaticSolver::solve_robust. On failure the
  // body is left at the last equilibrium and the stats say what failed
  // (failure) and how far the continuation got (reached).
  SolveStats solve();
  const SolveStats& last_stats() const { return last_stats_; }

  // Change Young's modulus (the shape changes only through gravity, node
  // loads and the table; forces scale, and so does the table's penalty
  // spring). Does not solve.
  void set_young_modulus(double E);

  // Optional extra load on a node (N), e.g. the cantilever's tip load.
  void set_node_load(int node, const Eigen::Vector3d& f);
  void clear_node_loads();

  // Force exerted by the body on grasp g's gripper (N), at the current state.
  // [loop]
  Eigen::Vector3d grasp_force(int g);

  int marker_count() const { return static_cast<int>(markers_.size()); }
  const Marker& marker(int i) const { return markers_[i]; }
  Eigen::Vector3d marker_position(int i) const;

  // Displacement summary: max and mean |x − X| over nodes, m.
  void displacement_summary(double& max_disp, double& mean_disp) const;

  QuasiStaticSolver& solver() { return *solver_; }
  // The table contact, or nullptr without a table.
  const TableContact* table() const { return table_.get(); }

 private:
  // The constructor's steps, in order. The clamped and grasp regions: for
  // each node -2 (free), -1 (clamped) or its grasp.
  std::vector<int> claim_regions();
  void init_state();
  void place_markers();
  // Elements, gravity as nodal loads, the solver and the table.
  void build_elements(const std::vector<int>& owner);
  void place_constrained();
  Marker surface_point(Face face, const std::array<int, 3>& tri, const Eigen::Vector3d& w,
                       const Eigen::Vector3d& rest) const;
  SolveStats continue_from_last_equilibrium();

  BodyConfig config_;
  BlockMesh mesh_;
  std::vector<int> clamped_nodes_;
  std::vector<std::vector<int>> grasp_nodes_;
  std::vector<Eigen::Vector3d> grasp_center_;
  std::vector<Eigen::AlignedBox3d> grasp_box_;
  std::vector<Eigen::Isometry3d> grasp_motion_, solved_motion_, target_motion_;
  Eigen::VectorXd backup_;   // 3N
  Eigen::VectorXd prev_eq_;  // 3N: the equilibrium before the last one (secant predictor)
  std::vector<char> constrained_;
  std::vector<Marker> markers_;
  Eigen::VectorXd rest_;                 // 3N
  Eigen::VectorXd x_;                    // 3N
  Eigen::VectorXd gravity_;              // 3N consistent nodal weights
  Eigen::VectorXd load_;                 // 3N gravity + node loads
  Eigen::VectorXd solved_load_;          // 3N: the load of the last equilibrium (continuation start)
  Eigen::VectorXd step_load_;            // 3N: the load of a continuation sub-step
  Eigen::VectorXd substep_backup_;       // 3N: the last converged continuation sub-step
  Eigen::VectorXd work_;                 // 3N
  std::unique_ptr<TableContact> table_;  // before solver_, which points to it
  std::unique_ptr<QuasiStaticSolver> solver_;
  SolveStats last_stats_;
};

// The default marker layout: five points along the centre line of the top
// face at 20 %, 35 %, 50 %, 65 % and 80 % of its length.
std::vector<MarkerSpec> default_markers();

}  // namespace softservo::sim
