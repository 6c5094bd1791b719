// Helpers for the simulator tests: build components the way the host does.
#pragma once

#include "sim/components.hpp"
#include "sim/world.hpp"

#include <softservo/component.hpp>

#include <doctest/doctest.h>

#include <array>
#include <chrono>
#include <initializer_list>
#include <memory>
#include <utility>

namespace simtest {

// A Context with the declared defaults of `specs`, then the given overrides.
inline softservo::Context context(const std::vector<softservo::ParamSpec>& specs,
                                  std::initializer_list<std::pair<const char*, softservo::Value>> set = {},
                                  softservo::World* world = nullptr, int task_dim = 0) {
  softservo::Context c;
  c.params = softservo::sim::default_params(specs);
  for (const auto& [k, v] : set) c.params.set(k, v);
  c.world = world;
  c.task_dim = task_dim;
  c.period = 0.004;
  return c;
}

// A 120 × 60 × 3 mm tet10 sheet (16 × 2 × 1 cells) lying on a table at
// z = 0.20, held at its x- face only (no clamp, no markers): lifting the
// grasp peels it off step by step, so the contact set changes.
inline softservo::sim::BodyConfig peeling_sheet() {
  using namespace softservo::sim;
  BodyConfig c;
  c.origin = {0.40, -0.03, 0.20};
  c.size = {0.12, 0.06, 0.003};
  c.cells = {16, 2, 1};
  c.element = ElementType::Tet10;
  c.young_modulus = 2e5;
  c.density = 1100;
  c.clamped.reset();
  c.grasps = {Face::XMinus};
  c.grasp_depth = 0.0;
  c.markers.clear();
  c.table.enabled = true;
  c.table.height = 0.20;
  return c;
}

inline std::unique_ptr<softservo::sim::ElasticWorld> world(
    std::initializer_list<std::pair<const char*, softservo::Value>> set = {}) {
  return std::make_unique<softservo::sim::ElasticWorld>(context(softservo::sim::ElasticWorld::params(), set));
}

// Tip deflection of a clamped bar (clamped at x-, load P along -z spread
// over the x+ face as consistent nodal loads of a uniform traction: with
// linear elements a quarter of each quad's share on each corner, with
// quadratic ones a third of each triangle's share on each of its mid-edge
// nodes, none on the corners). Mean over the tip face's nodes. Optionally
// reports the free dofs and the solve time.
inline double cantilever_tip(std::array<int, 3> cells, double L, double h, double E, double nu, double P,
                             softservo::sim::ElementType element = softservo::sim::ElementType::Tet4,
                             int* dofs = nullptr, double* seconds = nullptr) {
  using namespace softservo::sim;
  BodyConfig c;
  c.origin = Eigen::Vector3d::Zero();
  c.size = {L, h, h};
  c.cells = cells;
  c.element = element;
  c.young_modulus = E;
  c.poisson_ratio = nu;
  c.density = 0;
  c.gravity.setZero();
  c.clamped = Face::XMinus;
  c.grasps.clear();
  c.markers.clear();
  c.solver.tolerance = 1e-11;
  ElasticBody body(c);
  const double quad_force = P / (cells[1] * cells[2]);
  std::vector<Eigen::Vector3d> load(static_cast<std::size_t>(body.node_count()), Eigen::Vector3d::Zero());
  for (const auto& q : body.mesh().boundary()) {
    if (q.face != Face::XPlus) continue;
    if (element == ElementType::Tet4) {
      for (int n : q.nodes) load[static_cast<std::size_t>(n)].z() -= quad_force / 4;
      continue;
    }
    for (const auto& tri : {std::array<int, 3>{q.nodes[0], q.nodes[1], q.nodes[2]},
                            std::array<int, 3>{q.nodes[0], q.nodes[2], q.nodes[3]}})
      for (int k = 0; k < 3; ++k)
        load[static_cast<std::size_t>(body.mesh().midedge_node(tri[k], tri[(k + 1) % 3]))].z() -= quad_force / 6;
  }
  for (int n = 0; n < body.node_count(); ++n)
    if (load[static_cast<std::size_t>(n)].squaredNorm() > 0) body.set_node_load(n, load[static_cast<std::size_t>(n)]);
  const auto t0 = std::chrono::steady_clock::now();
  const SolveStats st = body.solve();
  if (seconds) *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (dofs) *dofs = body.solver().free_dofs();
  REQUIRE(st.converged);
  const auto tip = body.mesh().select(Face::XPlus, 0.0);
  double w = 0;
  for (int n : tip) w += body.position(n).z() - body.mesh().rest()[n].z();
  return -w / static_cast<double>(tip.size());
}

}  // namespace simtest
