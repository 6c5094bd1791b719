// What the quasi-static solver keeps from one call to the next: the
// gradient's per-element shares, so a step that moved only the grasped nodes
// re-evaluates only the elements around them.
#include "sim/rest_elements.hpp"
#include "sim/solver.hpp"

#include <doctest/doctest.h>

#include <cstdio>
#include <random>

using namespace softservo::sim;

TEST_CASE("the kept gradient equals a full evaluation after moves of a few nodes, of all nodes, and of none") {
  BlockMesh mesh(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1, 0.06, 0.03), {8, 5, 3});
  const std::vector<TetRest> tets = rest_elements<TetRest>(mesh, mesh.tets());
  const int N = mesh.node_count();
  std::vector<char> constrained(static_cast<std::size_t>(N), 0);
  std::vector<int> end_nodes;  // the x = 0 face: "grasped"
  for (int n = 0; n < N; ++n)
    if (mesh.rest()[n].x() < 1e-9) {
      constrained[static_cast<std::size_t>(n)] = 1;
      end_nodes.push_back(n);
    }
  const double E = 1e5;
  QuasiStaticSolver solver(tets, Lame::from_young_poisson(E, 0.3), N, constrained, SolverOptions{},
                           E * 0.0125 * 0.0125);
  Eigen::VectorXd x(3 * N), full(3 * N);
  for (int n = 0; n < N; ++n) x.segment<3>(3 * n) = mesh.rest()[n];
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1e-3, 1e-3);
  double worst = 0;
  int checked = 0;
  for (int k = 0; k < 200; ++k) {
    if (k % 10 == 9) {  // every node moves (a Newton update)
      for (int i = 0; i < 3 * N; ++i) x[i] += 0.2 * u(rng);
    } else if (k % 10 != 4) {  // the grasped face moves (a new step); at k % 10 == 4 nothing moves
      const Eigen::Vector3d d(u(rng), u(rng), u(rng));
      for (int n : end_nodes) x.segment<3>(3 * n) += d;
    }
    const Eigen::VectorXd* kept = solver.kept_energy_gradient(x);
    REQUIRE(kept != nullptr);
    REQUIRE(solver.energy_gradient(x, full));
    const double scale = full.cwiseAbs().maxCoeff();
    REQUIRE(scale > 0);
    worst = std::max(worst, (*kept - full).cwiseAbs().maxCoeff() / scale);
    ++checked;
  }
  std::printf("kept vs full gradient over %d calls: worst relative difference %.3e\n", checked, worst);
  CHECK(worst < 1e-12);
}

TEST_CASE("the kept gradient follows a change of material") {
  BlockMesh mesh(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1, 0.06, 0.03), {4, 3, 2});
  const std::vector<TetRest> tets = rest_elements<TetRest>(mesh, mesh.tets());
  const int N = mesh.node_count();
  std::vector<char> constrained(static_cast<std::size_t>(N), 0);
  constrained[0] = 1;
  QuasiStaticSolver solver(tets, Lame::from_young_poisson(1e5, 0.3), N, constrained, SolverOptions{}, 1.0);
  Eigen::VectorXd x(3 * N), full(3 * N);
  for (int n = 0; n < N; ++n) x.segment<3>(3 * n) = 1.01 * mesh.rest()[n];
  REQUIRE(solver.kept_energy_gradient(x) != nullptr);
  solver.set_material(Lame::from_young_poisson(3e5, 0.3), 1.0);  // same positions, stiffer
  const Eigen::VectorXd* kept = solver.kept_energy_gradient(x);
  REQUIRE(kept != nullptr);
  REQUIRE(solver.energy_gradient(x, full));
  CHECK((*kept - full).cwiseAbs().maxCoeff() <= 1e-12 * full.cwiseAbs().maxCoeff());
}
